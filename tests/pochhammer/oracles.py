"""Independent oracles for the tracer tests.

None of these use the tracer's continuation: they scan the determinant on fine grids
(the plain approach), or evaluate the original complex form of Eq. (1) with mpmath.
"""

import math

import mpmath
import numpy as np
from scipy import special

#: Grid points of the bracketing scans. Roots closer together than the grid spacing
#: (w_max * 1.6 / SCAN_POINTS) would be missed by the oracle, never invented by it.
SCAN_POINTS = 100_000


def _f01(z):
    """J0(s), J1(s)/s for z = s^2 >= 0; e^-s I0(s), e^-s I1(s)/s for z = -s^2 < 0."""
    s = np.sqrt(np.abs(z))
    ss = np.where(s == 0, 1.0, s)
    f0 = np.where(z < 0, special.i0e(s), special.j0(s))
    f1 = np.where(s == 0, 0.5, np.where(z < 0, special.i1e(ss), special.j1(ss)) / ss)
    return f0, f1


def scan_determinant(x, w, r):
    """Eq. (1) divided by beta a, written out again here (not the package's algebra)."""
    A = r * w * w - x * x
    B = w * w - x * x
    (f0a, f1a), (f0b, f1b) = _f01(A), _f01(B)
    return (2 * A * (B + x * x) * f1a * f1b - (B - x * x) ** 2 * f0a * f1b
            - 4 * x * x * A * f1a * f0b)


def r_of(nu):
    return (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))


def scan_k_brackets(r, w, points=SCAN_POINTS):
    """Brackets [lo, hi] in x = k a of every sign change of D(x, w) at fixed w."""
    x = np.linspace(1e-9, 1.6 * w + 1.0, points)
    d = np.sign(scan_determinant(x, np.full_like(x, w), r))
    i = np.flatnonzero(d[:-1] * d[1:] < 0)
    return x[i], x[i + 1]


def count_w_below(r, x, w, points=SCAN_POINTS):
    """How many roots D(x, w') = 0 lie in 0 < w' < w at fixed x (a rank at fixed k).

    D vanishes identically at w' = 0 (the static line), so the scan starts at 1e-3 x,
    far below L(0,1), which is near w' = (c_0/c_s) x >= x at small x.
    """
    ww = np.linspace(1e-3 * x, w, points)
    d = np.sign(scan_determinant(np.full_like(ww, x), ww, r))
    return int(np.sum(d[:-1] * d[1:] < 0))


def eq1_complex(x, w, r, dps=None):
    """Eq. (1) of Knak et al. (2022), times a^4, in complex mpmath exactly as printed.

    Works at the caller's precision (so mpmath.diff can raise it); with ``dps`` given,
    at that many digits.
    """
    if dps is not None:
        with mpmath.workdps(dps):
            return eq1_complex(x, w, r)
    x, w, r = mpmath.mpf(x), mpmath.mpf(w), mpmath.mpf(r)
    p = mpmath.sqrt(mpmath.mpc(r * w * w - x * x))
    q = mpmath.sqrt(mpmath.mpc(w * w - x * x))
    j0, j1 = (lambda z: mpmath.besselj(0, z)), (lambda z: mpmath.besselj(1, z))
    val = (2 * p * (q * q + x * x) * j1(p) * j1(q) - (q * q - x * x) ** 2 * j0(p) * j1(q)
           - 4 * x * x * p * q * j1(p) * j0(q))
    return val, p, q


def _real_eq1(x, w, r):
    """Eq. (1) divided by beta a: real for real (x, w) (Eq. (1) itself is imaginary where
    beta^2 < 0)."""
    val, _, q = eq1_complex(x, w, r)
    return (val / q).real


def secant_start(x0):
    """Two starting points for mpmath's secant next to x0: from x0 alone it takes x0 + 1/4
    as the second, and its first step can leave the root's basin (from 1.7e-14 of L(0,1)'s
    root at nu = -0.5, ka 0.42, it went to ka = -10.6)."""
    x0 = mpmath.mpf(x0)
    return (x0, x0 * (1 + mpmath.mpf(10) ** -8) if x0 else mpmath.mpf(10) ** -8)


def root_mp(x0, w, r, dps=40):
    """Root in x of Eq. (1) at fixed w by mpmath.findroot (secant), from x0."""
    with mpmath.workdps(dps):
        f = lambda x: _real_eq1(x, w, r)  # noqa: E731
        x = mpmath.findroot(f, secant_start(x0), verify=False)
        # verify here, relative to the slope (Eq. (1)'s values scale like w^4)
        step = f(x) / mpmath.diff(f, x)
        if not abs(step) <= mpmath.mpf(10) ** (-dps + 8) * abs(x):
            raise ValueError(f"mpmath root at x={x} not converged (Newton step {step})")
        return x


def group_mp(x, w, r, dps=40):
    """dw/dx on the curve through (x, w) by implicit differentiation of Eq. (1) in mpmath."""
    with mpmath.workdps(dps):
        f = lambda xx, ww: _real_eq1(xx, ww, r)  # noqa: E731
        x, w = mpmath.mpf(x), mpmath.mpf(w)
        fx = mpmath.diff(lambda t: f(t, w), x)
        fw = mpmath.diff(lambda t: f(x, t), w)
        return -fx / fw


def rayleigh_love(nu, ka):
    return 1.0 - nu * nu * ka * ka / 4.0


def math_isclose(a, b, rel):
    return math.isclose(a, b, rel_tol=rel)


def ab_partials_over_dx(det, x, w, r, dps=40, h=1e-12):
    """(D_A / D_x, D_B / D_x) of a pipe determinant by central differences in mpmath:
    ``det(x, w, r, ctx)`` returns (D, D_x, ...) at ``dps`` digits. A = r w^2 - x^2 alone
    moves with r at fixed x and w; B = w^2 - x^2 alone with w at fixed x and r w^2 (the
    determinant's entries depend on r and w only through A, B and x^2 - B). Relative
    step ``h``."""
    ctx = mpmath.MPContext()
    ctx.dps = dps
    xm, wm, rm, hm = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r), ctx.mpf(h)
    u = wm * wm
    Dx = det(xm, wm, rm, ctx)[1]
    fd_A = (det(xm, wm, rm * (1 + hm), ctx)[0] - det(xm, wm, rm * (1 - hm), ctx)[0]) / (2 * hm * rm * u)
    wp, wn = wm * (1 + hm), wm * (1 - hm)
    fd_B = ((det(xm, wp, rm * u / (wp * wp), ctx)[0] - det(xm, wn, rm * u / (wn * wn), ctx)[0])
            / (wp * wp - wn * wn))
    return float(fd_A / Dx), float(fd_B / Dx)
