"""Peak-to-peak group velocity from a sensor signal (the method of Knak et al. 2022:
the time between the envelope peaks of the direct arrival and its first echo)."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from pochhammer.checks import as_float_array, require_finite, require_positive

from ._analysis import DegenerateSignalWarning, envelope, fast_fft_length
from ._bursts import BAND_LEVEL, DEFAULT_CYCLES, burst_band

__all__ = ["PeakToPeak", "peak_to_peak_velocity", "speed_window", "SPEED_MARGIN", "SEPARATION",
           "PacketError",
           "MIN_PEAK_TO_MEDIAN", "MIN_WIDTH_FRACTION", "CENTROID_TOLERANCE"]

#: Between the two packets the envelope must fall below this fraction of the smaller
#: peak, or the packets are taken to overlap (and no velocity is returned).
SEPARATION = 0.5
#: A packet is there only if its envelope peak is at least this many times the noise
#: level: the median of the envelope before the direct arrival's window opens (the
#: pre-trigger record; the whole record's if that holds fewer than NOISE_MIN_SAMPLES).
#: In Gaussian noise alone the largest envelope peak is about 4 times the median.
MIN_PEAK_TO_MEDIAN = 10.0
NOISE_MIN_SAMPLES = 16
#: With the burst's ``delay`` (half its duration) known, a packet is a packet only if the
#: envelope's full width at half maximum is at least this fraction of ``delay`` (an
#: N-cycle Hann burst's is ``delay``; dispersion only widens it; noise peaks are a few
#: samples wide).
MIN_WIDTH_FRACTION = 0.5
#: With the burst's ``frequency`` known, each packet's spectral centroid must lie within
#: this relative distance of it; else the record holds something else (e.g. what leaks
#: through a chain driven above its cutoff).
CENTROID_TOLERANCE = 0.5
#: Default margin of :func:`speed_window`: the window reaches this relative distance
#: below the slowest and above the fastest group velocity of the burst's band.
SPEED_MARGIN = 0.1
#: Group velocities sampled across the band by :func:`speed_window`.
WINDOW_POINTS = 65


class PacketError(ValueError):
    """The direct arrival and its echo could not be told apart (with strict=True)."""


@dataclass(frozen=True)
class PeakToPeak:
    """Result of :func:`peak_to_peak_velocity`.

    velocity : m/s, ``2 L / (t_echo - t_direct)``; NaN when ``ok`` is False.
    t_direct, t_echo : envelope peak times, s (sub-sample), NaN when not found.
    ok : bool; ``reason`` says why not.
    """

    velocity: float
    t_direct: float
    t_echo: float
    ok: bool
    reason: str = ""


def check_record(t, x, travel_length, speed_range) -> tuple:
    """The checks every extractor makes of its record and windows: (t, x, dt, L, c_min,
    c_max), or a ValueError naming what is wrong."""
    # not copied: the extractors only read t and x (a copy costs as much as the checks)
    t = as_float_array("t", t, copy=False)
    x = as_float_array("x", x, copy=False)
    if t.size != x.size:
        raise ValueError(f"t and x must have one length; got {t.size} and {x.size}")
    if t.size < 8:
        raise ValueError(f"t holds {t.size} samples; need at least 8")
    dt = t[1] - t[0]
    # max |diff - dt| <= tol, from the extremes of diff (rounding is monotonic, so the
    # same test exactly, with one temporary array instead of three)
    d = np.diff(t)
    if not max(d.max() - dt, dt - d.min()) <= 1e-6 * abs(dt):
        raise ValueError("t must be uniformly spaced")
    L = require_positive("travel_length", travel_length)
    try:
        c_min, c_max = (float(v) for v in speed_range)
    except (TypeError, ValueError):
        raise ValueError(f"speed_range={speed_range!r} must be (c_min, c_max) in m/s") from None
    if not (0 < c_min < c_max < 3 * c_min):
        raise ValueError(f"speed_range={speed_range!r} must satisfy 0 < c_min < c_max < 3 c_min "
                         "(else the direct and echo windows overlap)")
    return t, x, dt, L, c_min, c_max


def speed_window(group_velocity, frequency: float, *, cycles: int = DEFAULT_CYCLES,
                 level: float = BAND_LEVEL, margin: float = SPEED_MARGIN) -> tuple:
    """The speed range (c_min, c_max), m/s, in which a burst's packet travels: the group
    velocities of the medium over the burst's band, widened by ``margin``.

    Parameters
    ----------
    group_velocity : callable
        Frequencies (Hz, array) -> group velocity (m/s) of the mode that carries the burst;
        NaN (or <= 0) where it carries nothing.
    frequency : float
        Burst centre frequency, Hz.
    cycles, level : see :func:`burst_band`.
    margin : float
        Relative widening, 0 <= margin < 0.5 (:data:`SPEED_MARGIN`).

    Returns
    -------
    (c_min, c_max) for :func:`peak_to_peak_velocity`'s ``speed_range``: the band's group
    velocities sampled at :data:`WINDOW_POINTS` frequencies, times (1 - margin, 1 + margin).

    Raises
    ------
    PacketError
        The medium does not carry the whole band (a cutoff inside it), or its group
        velocities there spread so far (c_max >= 3 c_min with the margins) that the direct
        arrival's window and the echo's overlap: no peak-to-peak velocity can be measured.
    """
    f = require_positive("frequency", frequency)
    margin = require_finite("margin", margin)
    if not 0.0 <= margin < 0.5:
        raise ValueError(f"margin={margin!r} must satisfy 0 <= margin < 0.5")
    lo, hi = burst_band(f, cycles=cycles, level=level)
    grid = np.linspace(max(lo, 1e-3 * f), hi, WINDOW_POINTS)
    c = np.asarray(group_velocity(grid), dtype=float)
    if c.shape != grid.shape:
        raise ValueError(f"group_velocity returned shape {c.shape} for {grid.size} frequencies")
    bad = ~(np.isfinite(c) & (c > 0))
    if bad.any():
        raise PacketError(f"the medium does not carry the whole band {lo:.4g}-{hi:.4g} Hz of the "
                          f"{f:.4g} Hz burst (no group velocity at {grid[bad][0]:.4g} Hz)")
    c_min, c_max = (1 - margin) * c.min(), (1 + margin) * c.max()
    if not c_max < 3 * c_min:
        raise PacketError(f"the {f:.4g} Hz burst's band {lo:.4g}-{hi:.4g} Hz spans group velocities "
                          f"{c.min():.4g}-{c.max():.4g} m/s: with the margin {margin:g} the direct "
                          "arrival's window and the echo's overlap (c_max >= 3 c_min)")
    return float(c_min), float(c_max)


def _subsample_peak(t, env, i):
    """Peak time by a parabola through log(env) at i-1, i, i+1 (exact for a Gaussian)."""
    y0, y1, y2 = np.log(env[i - 1:i + 2])
    den = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / den if den < 0 else 0.0
    return t[i] + shift * (t[1] - t[0])


def _half_width(env, i):
    """Samples from peak i to where the envelope first falls below half of it, each side.

    Searched outwards in chunks that double, not over the whole record: a packet's
    half-width is a small part of it."""
    half = 0.5 * env[i]
    lo, hi = 0, env.size
    span = 256
    start = i
    while start > 0:  # the last sample below half before i
        a = max(0, start - span)
        below = np.flatnonzero(env[a:start] < half)
        if below.size:
            lo = a + int(below[-1]) + 1
            break
        start, span = a, 2 * span
    span = 256
    start = i
    while start < env.size:  # the first sample below half from i on
        b = min(env.size, start + span)
        above = np.flatnonzero(env[start:b] < half)
        if above.size:
            hi = start + int(above[0])
            break
        start, span = b, 2 * span
    return lo, hi


@lru_cache(maxsize=256)
def _hann(n: int) -> np.ndarray:
    w = np.hanning(n)
    w.setflags(write=False)
    return w


def _centroid(x, dt, lo, hi):
    """Power-weighted mean frequency (Hz) of x[lo:hi] under a Hann window."""
    seg = x[lo:hi] * _hann(hi - lo)
    m = fast_fft_length(seg.size)  # zero padding only samples the same spectrum finer
    p = np.abs(np.fft.rfft(seg, m)) ** 2
    f = np.fft.rfftfreq(m, dt)
    return float((f * p).sum() / p.sum()) if p.sum() > 0 else math.nan


def peak_to_peak_velocity(t, x, travel_length: float, *, speed_range, delay: float = 0.0,
                          frequency: float | None = None, separation: float = SEPARATION,
                          strict: bool = False, envelope_of_x=None) -> PeakToPeak:
    """Velocity from the envelope peaks of the direct arrival and its first echo.

    Parameters
    ----------
    t : array_like
        Uniform time base, s.
    x : array_like
        Sensor signal at the far end (any unit).
    travel_length : float
        Source-to-sensor distance L, m; the echo travels 2 L further.
    speed_range : (float, float)
        Slowest and fastest group velocity the packet may have, m/s. The direct arrival
        is sought in ``delay + [L/c_max, L/c_min]`` and the echo in
        ``delay + [3L/c_max, 3L/c_min]``; the windows must not overlap (c_max < 3 c_min).
    delay : float
        Time of the excitation's own envelope peak, s (N / 2f for an N-cycle burst). When
        > 0 it also sets the narrowest packet accepted (:data:`MIN_WIDTH_FRACTION`).
    frequency : float, optional
        The burst's centre frequency, Hz: each packet's spectral centroid must be within
        :data:`CENTROID_TOLERANCE` of it.
    separation : float
        See :data:`SEPARATION`.
    strict : bool
        Raise :class:`PacketError` instead of returning a flagged result.
    envelope_of_x : array_like, optional
        ``envelope(x)`` if already computed (e.g. for many signals in one call of
        :func:`envelope` along an axis); it must have x's length.

    Returns
    -------
    PeakToPeak
        A peak at the edge of its window (no packet inside), windows beyond the record,
        overlapping packets, a packet no stronger than the record's noise
        (:data:`MIN_PEAK_TO_MEDIAN`), narrower than the burst
        (:data:`MIN_WIDTH_FRACTION`) or of another frequency (:data:`CENTROID_TOLERANCE`)
        give ``ok=False`` with a reason, never a wrong number. A constant signal warns
        (DegenerateSignalWarning) and gives NaN.
    """
    t, x, dt, L, c_min, c_max = check_record(t, x, travel_length, speed_range)
    delay = require_finite("delay", delay)
    if frequency is not None:
        frequency = require_positive("frequency", frequency)
    if not 0 < separation < 1:
        raise ValueError(f"separation={separation!r} must satisfy 0 < separation < 1")

    def fail(reason):
        if strict:
            raise PacketError(reason)
        return PeakToPeak(math.nan, math.nan, math.nan, False, reason)

    if np.ptp(x) == 0:
        warnings.warn("peak_to_peak_velocity: constant signal, no packet: NaN",
                      DegenerateSignalWarning, stacklevel=2)
        return PeakToPeak(math.nan, math.nan, math.nan, False, "constant signal")
    if envelope_of_x is None:
        env = envelope(x)
    else:
        env = as_float_array("envelope_of_x", envelope_of_x, copy=False)  # only read
        if env.size != x.size:
            raise ValueError(f"envelope_of_x has {env.size} samples; x has {x.size}")
    peaks = []
    quiet = int(np.searchsorted(t, delay + L / c_max))  # samples before any packet can arrive
    noise = float(np.median(env[:quiet] if quiet >= NOISE_MIN_SAMPLES else env))
    for name, lo, hi in (("direct arrival", delay + L / c_max, delay + L / c_min),
                         ("echo", delay + 3 * L / c_max, delay + 3 * L / c_min)):
        if lo >= t[-1]:
            return fail(f"{name} window [{lo:.6g}, {hi:.6g}] s starts after the record ends "
                        f"({t[-1]:.6g} s)")
        hi = min(hi, t[-1])  # a packet found before the record ends is still measured
        i0 = int(np.searchsorted(t, lo))
        i1 = int(np.searchsorted(t, hi, side="right"))
        if i1 - i0 < 3:
            return fail(f"{name} window holds fewer than 3 samples")
        i = i0 + int(np.argmax(env[i0:i1]))
        if i in (i0, i1 - 1):
            return fail(f"{name}: the envelope has no peak inside its window (packet slower or "
                        f"faster than speed_range)")
        peaks.append(i)
    i1, i2 = peaks
    if env[i1:i2 + 1].min() > separation * min(env[i1], env[i2]):
        return fail("the direct arrival and its echo overlap (the envelope does not fall "
                    f"below {separation} of the smaller peak between them)")
    for name, i in (("direct arrival", i1), ("echo", i2)):
        if not env[i] >= MIN_PEAK_TO_MEDIAN * noise:
            return fail(f"{name}: its envelope peak is only {env[i] / noise:.3g} times the "
                        f"level before the direct arrival's window (the median envelope there: "
                        f"noise, or signal faster than the band; a packet needs "
                        f"{MIN_PEAK_TO_MEDIAN:g}): not a packet that stands out")
        lo, hi = _half_width(env, i)
        if delay > 0 and (hi - lo) * dt < MIN_WIDTH_FRACTION * delay:
            return fail(f"{name}: the envelope is {(hi - lo) * dt:.3g} s wide at half its peak, "
                        f"narrower than {MIN_WIDTH_FRACTION:g} x the burst's {delay:.3g} s: not a "
                        "packet of this burst")
        if frequency is not None:
            w = hi - lo
            fc = _centroid(x, dt, max(0, lo - w), min(x.size, hi + w))
            if not abs(fc / frequency - 1.0) <= CENTROID_TOLERANCE:
                return fail(f"{name}: its spectral centroid {fc:.4g} Hz is not within "
                            f"{CENTROID_TOLERANCE:g} of the burst's {frequency:.4g} Hz: it is not "
                            "this burst (e.g. leakage of a burst the medium does not carry)")
    t1 = _subsample_peak(t, env, i1)
    t2 = _subsample_peak(t, env, i2)
    return PeakToPeak(2 * L / (t2 - t1), t1, t2, True)
