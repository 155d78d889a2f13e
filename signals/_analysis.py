"""Envelopes, correlation and residuals (Knak et al. 2022: envelopes by the Hilbert
transform, PCC of envelopes, RSS of velocities against theory)."""

from __future__ import annotations

import warnings

import numpy as np
from scipy import fft as sfft
from scipy import signal as sps

__all__ = ["envelope", "pcc", "rss", "DegenerateSignalWarning"]


class DegenerateSignalWarning(UserWarning):
    """Input that has no meaningful answer (a constant signal, NaN values)."""


def envelope(x, *, axis: int = -1):
    """Magnitude of the analytic signal (Hilbert transform) along ``axis``.

    The transform runs on the signal zero-padded to a fast FFT length (a record of a
    prime number of samples would otherwise cost a slow FFT); the padding only touches
    the last few samples' envelope, as any finite record's end does.
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[axis]
    if n < 2:
        raise ValueError(f"x has {n} sample(s) along axis {axis}; need at least 2")
    m = sfft.next_fast_len(n, real=True)
    z = sps.hilbert(x, N=m, axis=axis)
    return np.abs(np.take(z, np.arange(n), axis=axis))


def pcc(a, b) -> float:
    """Pearson correlation coefficient of two signals on one time base.

    A constant input has no correlation: a DegenerateSignalWarning and NaN.
    """
    a = np.asarray(a, dtype=float).ravel()
    b = np.asarray(b, dtype=float).ravel()
    if a.size != b.size:
        raise ValueError(f"a and b must have one length (one time base); got {a.size} and {b.size}")
    if a.size < 2:
        raise ValueError("pcc needs at least 2 samples")
    da, db = a - a.mean(), b - b.mean()
    na, nb = np.sqrt((da * da).sum()), np.sqrt((db * db).sum())
    if na == 0 or nb == 0 or not np.isfinite(na * nb):
        warnings.warn("pcc of a constant or non-finite signal is undefined: NaN",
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
    return float(((m - r) ** 2).sum())
