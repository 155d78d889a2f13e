"""Torsional modes T(0,n) of a solid rod: exact, no tracing needed.

With u_theta = V(r) e^{i(kz - omega t)} the only traction on r = a is
sigma_rtheta / mu = V' - V/r, and for V = J1(beta r)/beta it is -beta^2 r^2 g_2(beta^2 r^2)
(g_2(z) = J2(s)/s^2), so the frequency equation is B g_2(B) = 0, B = (beta a)^2
(Pochhammer 1876). Its roots are B = 0 -- T(0,1), the rigid twist u_theta = r, a genuine
mode with omega = c_s k -- and beta a = j_{2,n-1}, the zeros of J2. Hence, exactly,

    w^2 = x^2 + j_{2,n-1}^2      (x = k a, w = omega a / c_s),   c_g c_ph = c_s^2,

independent of nu; no zero-group-velocity point, no backward wave.

References
----------
L. Pochhammer, J. reine angew. Math. 81 (1876) 324-336.
M. Abramowitz and I. A. Stegun, Handbook of Mathematical Functions (1964), Table 9.5.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy import special

__all__ = ["bessel_j2_zeros", "torsional_zeros", "torsional_roots"]


@functools.lru_cache(maxsize=16)
def _zeros(count: int) -> np.ndarray:
    z = special.jn_zeros(2, count)
    # one Newton step on J2 (J2' = J1 - 2 J2 / s) takes SciPy's zeros to the last bit
    return z - special.jv(2, z) / (special.jv(1, z) - 2.0 * special.jv(2, z) / z)


def bessel_j2_zeros(w_limit: float) -> np.ndarray:
    """The zeros j_{2,n} of J2 up to ``w_limit`` (they are about pi apart)."""
    count = int(w_limit / math.pi) + 3
    z = _zeros(count)
    return z[z <= w_limit]


def torsional_zeros(eta: float, w_limit: float, *, precision: str = "double", dps: int = 30):
    """The shear roots beta b of T(0,n), n >= 2, up to ``w_limit``: zeros of J2 for a
    solid rod (eta = 0), of the Bessel cross product for a pipe (pochhammer._pipe)."""
    if eta == 0.0:
        zeros = bessel_j2_zeros(w_limit)
    else:
        from ._pipe import torsional_pipe_zeros
        zeros = torsional_pipe_zeros(eta, w_limit)
    if precision == "mpmath" and zeros.size:
        import mpmath

        with mpmath.workdps(dps):
            if eta == 0.0:
                zeros = np.array([float(mpmath.besseljzero(2, n + 1)) for n in range(zeros.size)])
            else:
                from ._mp_bessel import jy_n

                e = mpmath.mpf(eta)

                def f(q):
                    (ja, ya), (jb, yb) = jy_n(mpmath.mp, 2, q * e), jy_n(mpmath.mp, 2, q)
                    return ja * yb - jb * ya
                zeros = np.array([float(mpmath.findroot(f, mpmath.mpf(z))) for z in zeros])
    return zeros


def torsional_roots(w: np.ndarray, *, precision: str = "double", dps: int = 30, eta: float = 0.0):
    """Every T(0,n) root at the dimensionless frequencies ``w`` (>= 0), as a Roots, for a
    solid rod (``eta`` 0) or a pipe of radius ratio ``eta``.

    A query exactly at a cutoff gets its k = 0 root (as for L(0,n)). With
    ``precision="mpmath"`` the shear roots come from mpmath at ``dps`` digits.
    """
    from ._tracer import Roots

    w = np.asarray(w, dtype=float)
    zeros = torsional_zeros(eta, float(w.max()) if w.size else 0.0, precision=precision, dps=dps)
    cut = np.concatenate([[0.0], zeros])
    query, mode, x, slope, res = [], [], [], [], []
    for q, wq in enumerate(w):
        for n, j in enumerate(cut):
            if j > wq:
                break
            xq = math.sqrt((wq - j) * (wq + j))  # no cancellation near the cutoff
            query.append(q)
            mode.append(n + 1)
            x.append(xq)
            # c_g / c_s = dw/dx = x / w; T(0,1) at w = 0 leaves the origin at c_s
            slope.append(xq / wq if wq > 0 else 1.0)
            res.append(_backward_error(xq, wq, eta) if n else 0.0)
    n = len(query)
    query, mode, x = np.asarray(query, dtype=np.int64), np.asarray(mode, dtype=np.int64), np.asarray(x)
    idx = np.lexsort((x, query))
    return Roots(query[idx], mode[idx], x[idx], w[query][idx] if n else np.empty(0),
                 np.asarray(slope)[idx], np.ones(n, dtype=bool), np.asarray(res)[idx], cut,
                 np.full(n, "", dtype=object))


def _backward_error(x: float, w: float, eta: float = 0.0) -> float:
    """|D| / (|x D_x| + |w D_w|) of D(beta b) (J2, or the pipe's cross product),
    beta b = sqrt(w^2 - x^2)."""
    b = math.sqrt(max(w * w - x * x, 0.0))
    if b == 0.0:
        return 0.0
    if eta == 0.0:
        D, d = special.jv(2, b), special.jvp(2, b)
    else:
        e = eta
        D = special.jv(2, b * e) * special.yv(2, b) - special.jv(2, b) * special.yv(2, b * e)
        d = (e * special.jvp(2, b * e) * special.yv(2, b) + special.jv(2, b * e) * special.yvp(2, b)
             - special.jvp(2, b) * special.yv(2, b * e) - e * special.jv(2, b) * special.yvp(2, b * e))
    den = abs(d) * (x * x + w * w) / b
    return abs(float(D)) / den if den else math.inf
