"""An mpmath oracle for every root x = k a of the L(0,n) determinant at one w.

Written apart from the tracer (its determinant is oracles._real_eq1: Eq. (1) as printed,
complex mpmath, divided by beta a). Separated roots: sign changes of a double-precision
scan of oracles.scan_determinant (its own SciPy form), refined by bisection in mpmath.
Close pairs (an avoided crossing, roots as close as 1e-12 x): a scan in mpmath of a
window around the place given, where every local extremum of D that D's sign says may
dip through zero is located by golden section and, if it does, split into its two roots.
"""

import mpmath
import numpy as np
from oracles import _real_eq1, group_mp, scan_determinant

DPS = 40


def _bisect(f, a, b, fa, tol):
    for _ in range(400):
        m = (a + b) / 2
        fm = f(m)
        if fm == 0 or (b - a) < tol * abs(m):
            return m
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    return (a + b) / 2


def _extremum(f, a, b, sign, tol):
    """The x in [a, b] where sign * f is smallest (golden section)."""
    g = (mpmath.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = sign * f(c), sign * f(d)
    for _ in range(600):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = sign * f(c)
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = sign * f(d)
        if b - a < tol * abs(a):
            break
    return (a + b) / 2


def _rayleigh_over_shear(r):
    """c_R / c_s: the root in (0, 1) of (2 - q)^2 - 4 sqrt(1 - r q) sqrt(1 - q), q = xi^2,
    divided by q (which removes the trivial root), by bisection."""
    def g(q):
        return ((2 - q) ** 2 - 4 * np.sqrt(1 - r * q) * np.sqrt(1 - q)) / q
    lo, hi = 1e-9, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if np.sign(g(mid)) == np.sign(g(lo)):
            lo = mid
        else:
            hi = mid
    return float(np.sqrt(0.5 * (lo + hi)))


def roots_at_w(r, w, *, windows=(), window_points=4000, points=200_000, dps=DPS):
    """Every root x at fixed w, ascending, with dw/dx at each.

    The scan reaches x = w / (phase speed floor) + 1, the floor being 0.8 min(c_0, c_R)
    (L(0,1) dips a little below c_R, never far). ``windows``: (lo, hi) intervals where
    close pairs may be (searched in mpmath).
    """
    nu = (1.0 - 2.0 * r) / (2.0 * (1.0 - r))
    floor = 0.8 * min(np.sqrt(2.0 * (1.0 + nu)), _rayleigh_over_shear(r), 1.0)
    ctx_tol = mpmath.mpf(10) ** (-dps + 6)
    found = []
    with mpmath.workdps(dps):
        wm, rm = mpmath.mpf(w), mpmath.mpf(r)
        f = lambda t: _real_eq1(t, wm, rm)  # noqa: E731
        x = np.linspace(1e-7, w / floor + 1.0, points)
        d = np.sign(scan_determinant(x, np.full_like(x, w), r))
        inside = np.zeros(x.size, dtype=bool)
        for lo, hi in windows:
            inside |= (x >= lo) & (x <= hi)
        for i in np.flatnonzero((d[:-1] * d[1:] < 0) & ~inside[:-1] & ~inside[1:]):
            a, b = mpmath.mpf(x[i]), mpmath.mpf(x[i + 1])
            found.append(_bisect(f, a, b, f(a), ctx_tol))
        for lo, hi in windows:
            grid = [mpmath.mpf(lo) + (mpmath.mpf(hi) - mpmath.mpf(lo)) * k / window_points
                    for k in range(window_points + 1)]
            vals = [f(t) for t in grid]
            for k in range(window_points):
                if mpmath.sign(vals[k]) != mpmath.sign(vals[k + 1]):
                    found.append(_bisect(f, grid[k], grid[k + 1], vals[k], ctx_tol))
            for k in range(1, window_points):
                s = mpmath.sign(vals[k])
                if s != mpmath.sign(vals[k - 1]) or s != mpmath.sign(vals[k + 1]):
                    continue
                if not (s * vals[k] <= s * vals[k - 1] and s * vals[k] <= s * vals[k + 1]):
                    continue  # not a local extremum towards zero
                xe = _extremum(f, grid[k - 1], grid[k + 1], s, ctx_tol)
                fe = f(xe)
                if mpmath.sign(fe) != s:  # dips through zero: a close pair
                    found.append(_bisect(f, grid[k - 1], xe, vals[k - 1], ctx_tol))
                    found.append(_bisect(f, xe, grid[k + 1], fe, ctx_tol))
        found.sort()
        out = []
        for v in found:
            if not out or abs(v - out[-1]) > mpmath.mpf(10) ** (-dps + 10) * abs(v):
                out.append(v)
        slopes = [group_mp(v, wm, rm, dps=dps) for v in out]
    return out, slopes
