"""Tone bursts (SPEC section 4)."""

from __future__ import annotations

import numpy as np

from pochhammer._validation import require_positive

__all__ = ["tone_burst", "DEFAULT_CYCLES"]

#: Cycles of the study's excitation.
DEFAULT_CYCLES = 5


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
    f = require_positive("frequency", frequency)
    if not isinstance(cycles, (int, np.integer)) or isinstance(cycles, bool) or cycles < 1:
        raise ValueError(f"cycles={cycles!r} must be an integer >= 1")
    t = np.asarray(t, dtype=float)
    ph = 2 * np.pi * f * t
    s = amplitude * np.sin(ph) * 0.5 * (1 - np.cos(ph / cycles))
    return np.where((t >= 0) & (t <= cycles / f), s, 0.0)
