"""Tone bursts (Hann-windowed sines, the excitation of Knak et al. 2022) and their spectrum."""

from __future__ import annotations

import numpy as np

from pochhammer.checks import as_real_array, require_finite, require_integer, require_positive

__all__ = ["tone_burst", "tone_burst_spectrum", "burst_duration", "DEFAULT_CYCLES"]

#: Default number of cycles of a tone burst: 5, a common choice in guided-wave testing
#: (and the excitation of Knak et al. 2022).
DEFAULT_CYCLES = 5


def _check(frequency, cycles):
    return require_positive("frequency", frequency), require_integer("cycles", cycles, minimum=1)


def burst_duration(frequency: float, *, cycles: int = DEFAULT_CYCLES) -> float:
    """Length N / f of the burst, s."""
    f, n = _check(frequency, cycles)
    return n / f


def tone_burst(t, frequency: float, *, cycles: int = DEFAULT_CYCLES, amplitude: float = 1.0):
    """Hann-windowed sine: ``amplitude sin(2 pi f t) (1 - cos(2 pi f t / N)) / 2`` for
    ``0 <= t <= N / f``, else 0.

    Parameters
    ----------
    t : array_like
        Times, s (an explicit time base).
    frequency : float
        Centre frequency f, Hz (> 0).
    cycles : int
        N, the number of cycles (>= 1).
    amplitude : float
        Peak scale (units of the signal, e.g. N).

    Examples
    --------
    >>> import numpy as np
    >>> from signals import tone_burst
    >>> float(tone_burst(np.array([0.0]), 100e3)[0])
    0.0
    """
    f, n = _check(frequency, cycles)
    t = as_real_array("t", t)  # a NaN time has no burst value: refused, not zero
    amplitude = require_finite("amplitude", amplitude)
    ph = 2 * np.pi * f * t
    s = amplitude * np.sin(ph) * 0.5 * (1 - np.cos(ph / n))
    return np.where((t >= 0) & (t <= n / f), s, 0.0)


def tone_burst_spectrum(omega, frequency: float, *, cycles: int = DEFAULT_CYCLES,
                        amplitude: float = 1.0):
    """Fourier transform S(omega) = integral of s(t) exp(-i omega t) dt, in closed form.

    ``omega`` in rad/s (any shape); returns complex values in (units of s) * s.

    Notes
    -----
    s(t) = sin(a t)/2 - [sin(a+ t) + sin(a- t)]/4 on [0, T], a = 2 pi f, a+- = a (1 +- 1/N),
    and the integral of exp(i b t) over [0, T] is T exp(i b T / 2) sinc(b T / 2 pi).
    """
    f, n = _check(frequency, cycles)
    w = as_real_array("omega", omega)
    amplitude = require_finite("amplitude", amplitude)
    T = n / f
    a = 2 * np.pi * f

    def E(b):
        return T * np.exp(0.5j * b * T) * np.sinc(b * T / (2 * np.pi))

    def sin_ft(c):  # integral of sin(c t) exp(-i w t) over [0, T]
        return (E(c - w) - E(-c - w)) / 2j

    return amplitude * (0.5 * sin_ft(a) - 0.25 * (sin_ft(a * (1 + 1 / n)) + sin_ft(a * (1 - 1 / n))))
