"""Envelopes, correlation and residuals (Knak et al. 2022: envelopes by the Hilbert
transform, PCC of envelopes, RSS of velocities against theory)."""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import fft as sfft
from scipy import signal as sps

from pochhammer.checks import as_real_array

__all__ = ["envelope", "pcc", "rss", "DegenerateSignalWarning"]


def _power_of_two(v: float) -> float:
    """The power of two nearest above |v| (1 for 0): dividing by it is exact."""
    if v == 0.0 or not math.isfinite(v):
        return 1.0
    return math.ldexp(1.0, math.frexp(v)[1])


class DegenerateSignalWarning(UserWarning):
    """Input that has no meaningful answer (a constant signal, NaN values)."""


def envelope(x, *, axis: int = -1):
    """Magnitude of the analytic signal (Hilbert transform) along ``axis``.

    The transform runs on the signal zero-padded to a fast FFT length (a record of a
    prime number of samples would otherwise cost a slow FFT); the padding only touches
    the last few samples' envelope, as any finite record's end does.
    """
    x = as_real_array("x", x)
    if x.ndim == 0:
        raise ValueError("x must have at least one axis")
    n = x.shape[axis]
    if n < 2:
        raise ValueError(f"x has {n} sample(s) along axis {axis}; need at least 2")
    # scaled by a power of two (exact) so that a signal near the overflow or underflow
    # limit gives the same envelope, scaled, as one of unit size
    scale = _power_of_two(np.max(np.abs(x)))
    m = sfft.next_fast_len(n, real=True)
    z = sps.hilbert(x / scale, N=m, axis=axis)
    return np.abs(np.take(z, np.arange(n), axis=axis)) * scale


def pcc(a, b) -> float:
    """Pearson correlation coefficient of two signals on one time base.

    A constant input has no correlation: a DegenerateSignalWarning and NaN.
    """
    a = as_real_array("a", a).ravel()
    b = as_real_array("b", b).ravel()
    if a.size != b.size:
        raise ValueError(f"a and b must have one length (one time base); got {a.size} and {b.size}")
    if a.size < 2:
        raise ValueError("pcc needs at least 2 samples")
    # each signal scaled by a power of two (exact): PCC is scale-free, and so its value
    # for signals of 1e-200 or 1e200 is that of the same signals at unit size
    a = a / _power_of_two(np.max(np.abs(a)))
    b = b / _power_of_two(np.max(np.abs(b)))
    da, db = a - a.mean(), b - b.mean()
    na, nb = np.sqrt((da * da).sum()), np.sqrt((db * db).sum())
    if na == 0 or nb == 0:
        warnings.warn("pcc of a constant signal is undefined: NaN",
                      DegenerateSignalWarning, stacklevel=2)
        return float("nan")
    return float((da * db).sum() / (na * nb))


def rss(model, reference) -> float:
    """Residual sum of squares sum((model - reference)^2), in the inputs' units squared.

    A NaN in either input (a velocity that could not be measured) gives NaN with a
    DegenerateSignalWarning naming how many entries were missing.
    """
    m = np.asarray(model, dtype=float)
    r = np.asarray(reference, dtype=float)
    if m.shape != r.shape:
        raise ValueError(f"model and reference must have one shape; got {m.shape} and {r.shape}")
    bad = ~(np.isfinite(m) & np.isfinite(r))
    if bad.any():
        warnings.warn(f"rss: {int(bad.sum())} of {bad.size} entries are not finite: NaN",
                      DegenerateSignalWarning, stacklevel=2)
        return float("nan")
    with np.errstate(over="ignore", under="ignore"):
        d = m - r
        out = float((d * d).sum())
        if math.isfinite(out) and (out > 1e-280 or out == 0.0):
            return out
        # squares that overflow or underflow: sum them scaled by a power of two
        scale = _power_of_two(np.max(np.abs(d)))
        q = d / scale
        out = float((q * q).sum()) * scale * scale
    if not math.isfinite(out):
        warnings.warn("rss: the sum of squares exceeds the largest double: inf",
                      DegenerateSignalWarning, stacklevel=2)
    return out
