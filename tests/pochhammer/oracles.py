"""Independent oracles for the tracer tests.

None of these use the tracer's continuation: they scan the determinant on fine grids
(the plain approach), or evaluate the original complex form of Eq. (1) with mpmath.
"""

import math

import mpmath
import numpy as np

from pochhammer._determinant import scaled_determinant

#: Grid points of the bracketing scans. Roots closer together than the grid spacing
#: (w_max * 1.6 / SCAN_POINTS) would be missed by the oracle, never invented by it.
SCAN_POINTS = 200_000


def r_of(nu):
    return (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))


def scan_k_brackets(r, w, points=SCAN_POINTS):
    """Brackets [lo, hi] in x = k a of every sign change of D(x, w) at fixed w."""
    x = np.linspace(1e-9, 1.6 * w + 1.0, points)
    d = np.sign(scaled_determinant(x, np.full_like(x, w), r)[0])
    i = np.flatnonzero(d[:-1] * d[1:] < 0)
    return x[i], x[i + 1]


def count_w_below(r, x, w, points=SCAN_POINTS):
    """How many roots D(x, w') = 0 lie in 0 < w' < w at fixed x (a rank at fixed k)."""
    ww = np.linspace(1e-9, w, points)
    d = np.sign(scaled_determinant(np.full_like(ww, x), ww, r)[0])
    return int(np.sum(d[:-1] * d[1:] < 0))


def eq1_complex(x, w, r, dps=40):
    """Eq. (1) of SPEC section 2, times a^4, in complex mpmath exactly as printed."""
    with mpmath.workdps(dps):
        x, w, r = mpmath.mpf(x), mpmath.mpf(w), mpmath.mpf(r)
        p = mpmath.sqrt(mpmath.mpc(r * w * w - x * x))
        q = mpmath.sqrt(mpmath.mpc(w * w - x * x))
        j0, j1 = (lambda z: mpmath.besselj(0, z)), (lambda z: mpmath.besselj(1, z))
        val = (2 * p * (q * q + x * x) * j1(p) * j1(q) - (q * q - x * x) ** 2 * j0(p) * j1(q)
               - 4 * x * x * p * q * j1(p) * j0(q))
        return val, p, q


def root_mp(x0, w, r, dps=40):
    """Root in x of Eq. (1) at fixed w by mpmath.findroot (secant), from x0."""
    with mpmath.workdps(dps):
        f = lambda x: eq1_complex(x, w, r, dps)[0].real  # noqa: E731  (real for real x, w)
        return mpmath.findroot(f, mpmath.mpf(x0), tol=mpmath.mpf(10) ** (-dps + 5))


def group_mp(x, w, r, dps=40):
    """dw/dx on the curve through (x, w) by implicit differentiation of Eq. (1) in mpmath."""
    with mpmath.workdps(dps):
        f = lambda xx, ww: eq1_complex(xx, ww, r, dps)[0].real  # noqa: E731
        fx = mpmath.diff(lambda t: f(t, w), x)
        fw = mpmath.diff(lambda t: f(x, t), w)
        return -fx / fw


def rayleigh_love(nu, ka):
    return 1.0 - nu * nu * ka * ka / 4.0


def math_isclose(a, b, rel):
    return math.isclose(a, b, rel_tol=rel)
