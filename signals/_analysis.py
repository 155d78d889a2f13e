"""Envelopes, correlation and residuals (Knak et al. 2022: envelopes by the Hilbert
transform, PCC of envelopes, RSS of velocities against theory)."""

from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import fft as sfft

from pochhammer.checks import as_real_array

__all__ = ["envelope", "pcc", "rss", "DegenerateSignalWarning", "fast_fft_length"]


def _power_of_two(v: float) -> float:
    """The power of two nearest above |v| (1 for 0): dividing by it is exact."""
    if v == 0.0 or not math.isfinite(v):
        return 1.0
    return math.ldexp(1.0, math.frexp(v)[1])


#: Odd factors allowed in :func:`fast_fft_length`: pocketfft is fastest on lengths that are
#: a power of two times a small odd number (measured: 30720 = 15 * 2^11 takes half the time
#: of 30375 = 3^5 * 5^3, SciPy's next_fast_len for 30001 samples).
FAST_ODD_FACTORS = (1, 3, 5, 9, 15)


def fast_fft_length(n: int) -> int:
    """The smallest length >= n of the form odd * 2^a, odd in :data:`FAST_ODD_FACTORS`."""
    n = int(n)
    if n < 1:
        raise ValueError(f"n={n!r} must be a positive number of samples")
    best = None
    for odd in FAST_ODD_FACTORS:
        m = odd
        while m < n:
            m *= 2
        best = m if best is None else min(best, m)
    return best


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
    m = fast_fft_length(n)
    xs = x / scale
    # in place from here on: fresh arrays of this size cost as much to fault in as the FFTs
    env = _hilbert(xs, m, axis)
    env *= env
    xs *= xs
    env += xs
    np.sqrt(env, out=env)
    env *= scale
    return env


def _hilbert(x, m: int, axis: int):
    """The Hilbert transform of x zero-padded to m samples along ``axis``, on x's own
    samples (a view of the m-sample transform): the imaginary part of
    scipy.signal.hilbert's analytic signal, whose real part is x itself. From two real
    FFTs (half the work of the complex inverse transform), and written here so that
    ``import signals`` does not load scipy.signal (and scipy.stats with it), 0.7 s of
    import for one transform."""
    n = x.shape[axis]
    X = sfft.rfft(x, m, axis=axis)
    h = np.full(X.shape[axis], -1j)
    h[0] = 0.0  # DC and (for even m) the Nyquist line have no quadrature part
    if m % 2 == 0:
        h[-1] = 0.0
    shape = [1] * X.ndim
    shape[axis] = h.size
    X *= h.reshape(shape)
    index = [slice(None)] * X.ndim
    index[axis] = slice(0, n)
    return sfft.irfft(X, m, axis=axis, overwrite_x=True)[tuple(index)]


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
