"""Two more velocity extractors beside the peak-to-peak one: the group delay from the
phase of the cross-spectrum between the direct arrival and its echo, and a
time-frequency ridge (short-time Fourier transform) of one record.

For a medium whose packets do not overlap, the echo's spectrum is the direct arrival's
times exp(-i k(omega) 2L): the cross-spectrum's phase is -2 L k(omega), so the group
delay -d(phase)/d(omega) = 2L / c_g(omega) at every frequency of the band, with none of
the envelope peak's bias under dispersion. The ridge method times each frequency's
energy maximum in the two packets; its resolution is the STFT window's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import fft as sfft

from pochhammer.checks import require_positive

from ._analysis import fast_fft_length
from ._bursts import BAND_LEVEL, DEFAULT_CYCLES, burst_band
from ._velocity import _subsample_peak, check_record

__all__ = ["BandVelocity", "group_delay_velocity", "ridge_velocity", "GATE_TAPER",
           "MAX_AMPLITUDE_MISMATCH"]

#: Fraction of each packet gate given to cosine ramps at each end.
GATE_TAPER = 0.1
#: In a lossless medium with free ends the echo's spectrum has the direct arrival's
#: magnitude; if |X_echo| / |X_direct| departs from 1 by more than this anywhere in the
#: band, a gate has cut a packet (or caught something else) and no velocity is returned.
#: Raise it for a medium that attenuates.
MAX_AMPLITUDE_MISMATCH = 0.05


@dataclass(frozen=True)
class BandVelocity:
    """A velocity extracted over the burst's band.

    velocity : m/s at the burst's centre frequency (NaN if not ok).
    frequencies : Hz, the band's lines used; velocities : m/s at each.
    ok : bool; reason : why not ("" if ok).
    """

    velocity: float
    frequencies: np.ndarray
    velocities: np.ndarray
    ok: bool
    reason: str = ""


def _check(t, x, travel_length, speed_range, frequency, cycles):
    t, x, dt, L, c_min, c_max = check_record(t, x, travel_length, speed_range)
    f0 = require_positive("frequency", frequency)
    return t, x, dt, L, c_min, c_max, f0, cycles / f0


def _gate(t, lo, hi):
    """A window that is 1 on [lo, hi] with cosine ramps of GATE_TAPER (hi - lo) outside."""
    ramp = GATE_TAPER * (hi - lo)
    w = np.zeros(t.size)
    inside = (t >= lo) & (t <= hi)
    w[inside] = 1.0
    for a, b, rising in ((lo - ramp, lo, True), (hi, hi + ramp, False)):
        sel = (t > a) & (t < b)
        s = (t[sel] - a) / ramp
        w[sel] = 0.5 * (1 - np.cos(np.pi * (s if rising else 1 - s)))
    return w


def _packet_gates(L, c_min, c_max, duration):
    """Gates of the direct arrival and the echo: their arrival windows, widened by the
    burst's duration (a packet's envelope starts at its arrival and lasts that long)."""
    return ((L / c_max, L / c_min + duration), (3 * L / c_max, 3 * L / c_min + duration))


def group_delay_velocity(t, x, travel_length: float, *, speed_range, frequency: float,
                         cycles: int = DEFAULT_CYCLES, level: float = BAND_LEVEL,
                         max_amplitude_mismatch: float = MAX_AMPLITUDE_MISMATCH) -> BandVelocity:
    """Group velocity 2L / tau_g(omega) from the cross-spectrum of the direct arrival and its
    first echo (the same record and windows as :func:`peak_to_peak_velocity`).

    Each packet is gated (its speed window widened by the burst's duration, cosine ramps
    of :data:`GATE_TAPER`), the phase of X_echo conj(X_direct) is unwrapped over the
    burst's band (:func:`burst_band` at ``level``) and differentiated: tau_g = -d phase /
    d omega. ``velocity`` is the value at the burst's centre frequency. Overlapping gates
    (the echo's starts before the direct one ends), a gate past the record's end, or an
    echo whose spectrum's magnitude departs from the direct one's by more than
    ``max_amplitude_mismatch`` (:data:`MAX_AMPLITUDE_MISMATCH`: a packet cut by its gate)
    give ok=False with the reason, never a number.
    """
    max_amplitude_mismatch = require_positive("max_amplitude_mismatch", max_amplitude_mismatch)
    t, x, dt, L, c_min, c_max, f0, T = _check(t, x, travel_length, speed_range, frequency, cycles)
    (a1, b1), (a2, b2) = _packet_gates(L, c_min, c_max, T)
    t0 = t - t[0]
    if b1 * (1 + GATE_TAPER) >= a2 - GATE_TAPER * (b2 - a2):
        return BandVelocity(math.nan, np.array([]), np.array([]), False,
                            "the direct arrival's gate and the echo's overlap (the band's speeds "
                            "spread too far for this travel length and burst)")
    if b2 * (1 + GATE_TAPER) > t0[-1]:
        return BandVelocity(math.nan, np.array([]), np.array([]), False,
                            f"the echo's gate ends at {b2:.4g} s, after the record ({t0[-1]:.4g} s)")
    m = fast_fft_length(2 * t.size)
    X1 = sfft.rfft(x * _gate(t0, a1, b1), m)
    X2 = sfft.rfft(x * _gate(t0, a2, b2), m)
    f = sfft.rfftfreq(m, dt)
    lo, hi = burst_band(f0, cycles=cycles, level=level)
    band = (f >= lo) & (f <= hi)
    if band.sum() < 3:
        return BandVelocity(math.nan, np.array([]), np.array([]), False,
                            "fewer than 3 spectral lines in the burst's band: a longer record is needed")
    ratio = np.abs(X2[band]) / np.abs(X1[band])
    worst = float(np.max(np.abs(ratio - 1)))
    if not worst <= max_amplitude_mismatch:
        return BandVelocity(math.nan, np.array([]), np.array([]), False,
                            f"the echo's spectrum departs from the direct arrival's by {worst:.3g} in "
                            f"magnitude over the band (more than {max_amplitude_mismatch:g}): a gate "
                            "cuts a packet or holds something else")
    phase = np.unwrap(np.angle(X2[band] * np.conj(X1[band])))
    om = 2 * np.pi * f[band]
    tau = -np.gradient(phase, om)
    v = 2 * L / tau
    vc = float(np.interp(f0, f[band], v))
    return BandVelocity(vc, f[band], v, bool(np.isfinite(vc) and vc > 0), "")


def ridge_velocity(t, x, travel_length: float, *, speed_range, frequency: float,
                   cycles: int = DEFAULT_CYCLES, window_periods: float = 4.0) -> BandVelocity:
    """Group velocity from a time-frequency ridge of one record: the short-time Fourier
    transform at the burst's centre frequency (Hann window of ``window_periods`` periods,
    centred on every sample), the time of its largest magnitude in the direct arrival's
    gate and in the echo's, v = 2L / (t_echo - t_direct). Its time resolution is the
    window's; its bias is measured in docs/signals.md.

    The one STFT row needed is the record demodulated at f0 and smoothed by the window,
    a single FFT convolution, rather than a whole STFT of which one row is kept."""
    t, x, dt, L, c_min, c_max, f0, T = _check(t, x, travel_length, speed_range, frequency, cycles)
    window_periods = require_positive("window_periods", window_periods)
    nw = max(8, int(round(window_periods / f0 / dt)))
    w = 0.5 * (1 - np.cos(2 * np.pi * np.arange(nw) / nw))  # periodic Hann
    n = x.size
    size = fast_fft_length(n + nw - 1)
    demod = x * np.exp(-2j * np.pi * f0 * dt * np.arange(n))
    full = sfft.ifft(sfft.fft(demod, size) * sfft.fft(w, size), size)
    # full[c + nw // 2] sums the samples under the window centred on sample c
    row = np.abs(full[nw // 2:nw // 2 + n])
    peaks = []
    for a, b in _packet_gates(L, c_min, c_max, T):
        sel = np.flatnonzero((t >= a) & (t <= b))
        if sel.size < 3:
            return BandVelocity(math.nan, np.array([]), np.array([]), False,
                                "a packet gate holds fewer than 3 samples")
        i = sel[int(np.argmax(row[sel]))]
        if i in (sel[0], sel[-1]) or i == 0 or i == row.size - 1:
            return BandVelocity(math.nan, np.array([]), np.array([]), False,
                                "the ridge has no maximum inside a packet's gate")
        peaks.append(_subsample_peak(t, row, i))
    v = 2 * L / (peaks[1] - peaks[0])
    return BandVelocity(float(v), np.array([f0]), np.array([v]), bool(v > 0), "")
