"""A solid rod's L(0,n) and F(m,n) roots next to a cutoff, resolved in double precision.

Near a cutoff w_c (k = 0) a branch runs as w = w_c + c x^2, and the condition number of
x at fixed w grows as 1 / x^2: in the bracket of Eq. (1) evaluated as it stands, x^2 is
lost in A = r w^2 - x^2 and B = w^2 - x^2, and the factor that vanishes at the cutoff
(J1(beta a) at a shear cutoff, 2 r f1(A) - f0(A) at a dilatational one) keeps only its
absolute accuracy (:func:`pochhammer._kernels.rod_root_noise` bounds what that costs).
The same bracket, written exactly as

    D(w, X) = D(w, 0) + X * G(w, X),        G(w, X) = int_0^1 D'(w, t X) dt,

(X = x^2, D' = dD/dX at fixed w) separates the two: the k = 0 value factorises,
D(w, 0) = B0^2 f1(B0) Q(A0) with B0 = w^2, A0 = r w^2, Q(z) = 2 r f1(z) - f0(z) (the
cutoffs' two families, Onoe, McNiven & Mindlin 1962), and each factor is summed as a
Taylor series about a double point z0 next to its zero, whose value there is computed
once in mpmath: the small factor then carries its full relative accuracy, with the
distance B0 - z0 or A0 - z0 formed exactly from the double w. G is the mean slope of
D over [0, X], a Gauss-Legendre sum of D' from the double tables, which does not
vanish at a (simple) cutoff, so its rounding is not amplified. A root of D there is
resolved to a few units of the double epsilon instead of 1 / x^2 times that, without
mpmath (a polish cost 0.4-2 ms a root).

F(m,n) is the same with the 3x3's determinant (pochhammer._flexural): its k = 0 value
-M32 (M11 M23 - M13 M21), the axial shear factor J_m'(beta a) times the plane-strain one,
is computed once in mpmath (:func:`mp_flexural_k0`, 0.3 ms against 0.4-0.6 ms for a
polish), and G from the tables as for L(0,n).

Every root solved here carries its own resolution bound (:data:`LOCAL_ULPS`,
:data:`LOCAL_F_ULPS`); one that does not meet rtol by it is left to the mpmath polish.

References
----------
Y. Onoe, H. D. McNiven, R. D. Mindlin, J. Appl. Mech. 29 (1962) 729-734 (the cutoff
frequencies of the rod's longitudinal modes from the k = 0 factors).
T. J. Dekker, Numer. Math. 18 (1971) 224-242 (the exact product of two doubles).
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np
from scipy import special

from ._bessel_table import table_eval
from ._determinant import combine_ab
from ._flexural import combine_flexural_ab
from ._kernels import FORM_FLEXURAL, FORM_GENERAL, det_rod

__all__ = ["LOCAL_ULPS", "LOCAL_F_ULPS", "LOCAL_MAX_X_RATIO", "TAYLOR_RADIUS", "TAYLOR_TERMS", "GAUSS_NODES", "local_root",
           "shear_taylor", "dilatational_taylor", "near_zero_taylor", "mp_flexural_k0"]

#: Scale of the resolution bound of a root solved here: units of the double epsilon times
#: the first-order rounding of each part (the Taylor sums' terms; the double factors' and
#: G's terms with every Bessel value at its envelope, which SciPy's values and so the
#: tables meet to about eps (1 + s / 2)). Calibrated against the independent mpmath
#: oracle's roots (Eq. (1) in complex mpmath): 900 roots within w / w_c - 1 = +-1e-10 to
#: 3e-2 of the cutoffs of random rods, nu -0.9 to 0.49, w_c up to 200, k a up to
#: LOCAL_MAX_X_RATIO w; the largest error was 0.62 of one unit (median 0.06), so 2 keeps
#: the bound 3.2x above every one (tests/pochhammer/test_cutoff_local.py checks 60 more).
#: At rtol = 1e-12 it refused 1 % of those next to a cutoff (k a <= 0.05 w) and 37 % of
#: those farther out, which the mpmath polish then takes.
LOCAL_ULPS = 2.0
#: ... and of a F(m,n) root's (D(w, 0) in mpmath; G's terms bounded through the entries,
#: cofactors and entry derivatives, each in absolute value, which counts most roundings
#: several times over): on 650 roots (m = 1, 2, 3, 5, 8, nu -0.9 to 0.49, cutoffs below
#: w = 60, w / w_c - 1 = +-1e-10 to 3e-2, k a up to LOCAL_MAX_X_RATIO w) against the
#: flexural oracle built from the potentials, the largest error was 0.19 of one unit
#: (median 0.02), so 0.6 keeps the bound 3.2x above every one. At rtol = 1e-12 it
#: refused 12 % of them (to mpmath).
LOCAL_F_ULPS = 0.6
#: A factor is summed as a Taylor series about the double z0 next to its nearest zero
#: when its argument's square root is within TAYLOR_RADIUS (radians of sqrt(z)) of
#: sqrt(z0); farther away it keeps its relative accuracy from the double tables.
TAYLOR_RADIUS = 0.5
#: Terms stored per Taylor series (within TAYLOR_RADIUS, the last is below 1e-20 of the
#: first; a sum whose last term is not below the double epsilon is refused).
TAYLOR_TERMS = 24
#: Gauss-Legendre nodes of G; the difference from GAUSS_CHECK_NODES nodes enters the
#: bound as G's quadrature error.
GAUSS_NODES = 8
GAUSS_CHECK_NODES = 5
#: Digits of the mpmath evaluations of the Taylor coefficients (the factor at z0 is
#: about 1e-16 of its scale; the upward recurrence loses up to ~15 more).
TAYLOR_DPS = 40

_EPS = 2.220446049250313e-16
_SPLIT = 134217729.0  # 2^27 + 1


def _nodes(n):
    t, wt = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * wt


_T8, _W8 = _nodes(GAUSS_NODES)
_T5, _W5 = _nodes(GAUSS_CHECK_NODES)


@numba.njit(cache=True)
def _two_prod(a, b):
    """a * b = p + e exactly (Dekker's product: no fused multiply-add needed)."""
    p = a * b
    t = _SPLIT * a
    ah = t - (t - a)
    al = a - ah
    t = _SPLIT * b
    bh = t - (t - b)
    bl = b - bh
    e = ((ah * bh - p) + ah * bl + al * bh) + al * bl
    return p, e


@numba.njit(cache=True)
def _two_sum(a, b):
    """a + b = s + e exactly (Knuth's sum)."""
    t = a + b
    bb = t - a
    return t, (a - (t - bb)) + (b - bb)


@numba.njit(cache=True)
def _table_at(zh, zl, tab, m):
    """(g_m, g_{m+1}, g_{m+2}) at z = zh + zl (a double-double) from the double table of
    order m, to first order in what the table's own argument misses: the table is
    evaluated at s = fl(sqrt(zh)), so at z' = s^2, and z - z' is formed exactly
    (g_n' = -g_{n+1} / 2, and g_{m+3} = (2 (m + 2) g_{m+2} - g_{m+1}) / z). Without this,
    the roundings of z and of sqrt move a value by eps sqrt(z) of its scale (3e-14 at
    s = 140)."""
    f0, f1, f2, _ = table_eval(zh, tab)
    if zh <= 1.0:  # (there both roundings are below an eps of the scale)
        return f0, f1, f2
    sq = math.sqrt(zh)
    p, e = _two_prod(sq, sq)
    d = ((zh - p) - e) + zl
    f3 = (2.0 * (m + 2.0) * f2 - f1) / zh
    return f0 - 0.5 * d * f1, f1 - 0.5 * d * f2, f2 - 0.5 * d * f3


@numba.njit(cache=True)
def _arguments(X, w, r):
    """A = r w^2 - X and B = w^2 - X as double-doubles (Ah, Al, Bh, Bl), from the doubles
    X, w, r taken as exact."""
    h, lo = _two_prod(w, w)
    h2, l2 = _two_prod(r, h)
    l2 += r * lo
    Ah, e = _two_sum(h2, -X)
    Bh, e2 = _two_sum(h, -X)
    return Ah, e + l2, Bh, e2 + lo


@numba.njit(cache=True)
def _taylor(coef, delta):
    """(sum, sum of |terms|, |last term|) of sum_k coef[k] delta^k."""
    s = 0.0
    a = 0.0
    p = 1.0
    last = 0.0
    for k in range(coef.shape[0]):
        t = coef[k] * p
        s += t
        a += abs(t) * (k + 2)  # (each power of delta adds a rounding)
        last = abs(t)
        p *= delta
    return s, a, last


@numba.njit(cache=True)
def _envelope(z, m, g0, g1, g2):
    """Upper bounds (e0, e1, e2) of what the tables' g_m, g_{m+1}, g_{m+2} at z are good
    to a few eps of: E / s^(m+k), E = |J_m(s)| + |J_{m+1}(s)| + |J_{m+2}(s)| (s = sqrt(z),
    at least 1), and at least |g_{m+k}| (below s = m, where J_m has no zeros)."""
    s = max(math.sqrt(abs(z)), 1.0)
    sm = s ** m
    e = sm * (abs(g0) + s * abs(g1) + s * s * abs(g2))
    return max(e / sm, abs(g0)), max(e / (sm * s), abs(g1)), max(e / (sm * s * s), abs(g2))


@numba.njit(cache=True)
def _n_longitudinal(X, A, B, a0, a1, a2, b0, b1, b2):
    """The terms of D' = D_X - D_A - D_B (combine_ab) in absolute value, each Bessel value
    at its envelope."""
    BpX, BmX = abs(B + X), abs(B - X)
    A, X = abs(A), abs(X)
    return (2.0 * A * a1 * b1 + 2.0 * BmX * a0 * b1 + 4.0 * A * a1 * b0
            + 2.0 * BpX * a1 * b1 + A * BpX * a2 * b1 + 0.5 * BmX * BmX * a1 * b1
            + 4.0 * X * a1 * b0 + 2.0 * X * A * a2 * b0
            + 2.0 * A * a1 * b1 + A * BpX * a1 * b2 + 2.0 * BmX * a0 * b1
            + 0.5 * BmX * BmX * a0 * b2 + 2.0 * X * A * a1 * b1)


@numba.njit(cache=True)
def _n_flexural(x, X, A, B, m, a0, a1, a2, b0, b1, b2):
    """sum_ij |C_ij| |dE_ij|: D' = sum_ij c_ij de_ij / dX (Jacobi's formula, as
    combine_flexural_ab) with each entry, cofactor and entry derivative bounded by its
    terms in absolute value (Bessel values at their envelopes): what one unit of rounding
    of every value changes D' by, to first order (the cofactors' own rounding is of the
    same size and goes into LOCAL_ULPS)."""
    A, B = abs(A), abs(B)
    XmB = abs(X - B)
    mm = m * (m - 1.0)
    # the entries (flexural_entries)
    E11 = XmB * a0 + 2.0 * mm * a0 + 2.0 * A * a1
    E12 = x * (B * b2 + b0)
    E13 = 2.0 * m * ((m - 1.0) * b0 + B * b1)
    E21 = 2.0 * m * ((m - 1.0) * a0 + A * a1)
    E22 = x * B * b2
    E23 = 2.0 * mm * b0 + 2.0 * B * b1 + B * b0
    E31 = 2.0 * x * (m * a0 + A * a1)
    E32 = m * b0 + XmB * b1
    E33 = m * x * b0
    # their derivatives in X at fixed w: e_x / (2 x) - e_A - e_B (combine_flexural_ab)
    d11 = 2.0 * a0 + 0.5 * XmB * a1 + mm * a1 + 2.0 * a1 + A * a2
    d12 = (B * b2 + b0) / (2.0 * x) + x * ((m + 1.0) * b2 + b1)
    d13 = 2.0 * m * (0.5 * (m - 1.0) * b1 + b1 + 0.5 * B * b2)
    d21 = 2.0 * m * (0.5 * (m - 1.0) * a1 + a1 + 0.5 * A * a2)
    d22 = B * b2 / (2.0 * x) + x * ((m + 1.0) * b2 + 0.5 * b1)
    d23 = mm * b1 + 2.0 * b1 + B * b2 + b0 + 0.5 * B * b1
    d31 = (m * a0 + A * a1) / x + 2.0 * x * (0.5 * m * a1 + a1 + 0.5 * A * a2)
    d32 = 2.0 * b1 + 0.5 * m * b1 + 0.5 * XmB * b2
    d33 = m * b0 / (2.0 * x) + 0.5 * m * x * b1
    return ((E22 * E33 + E23 * E32) * d11 + (E21 * E33 + E23 * E31) * d12 + (E21 * E32 + E22 * E31) * d13
            + (E12 * E33 + E13 * E32) * d21 + (E11 * E33 + E13 * E31) * d22 + (E11 * E32 + E12 * E31) * d23
            + (E12 * E23 + E13 * E22) * d31 + (E11 * E23 + E13 * E21) * d32 + (E11 * E22 + E12 * E21) * d33)


@numba.njit(cache=True)
def _d_prime(X, w, r, m, tab):
    """(D', its rounding bound / eps) at X = x^2 and w: dD/dX at fixed w of the rod's
    bracket of Eq. (1) (m = 0: combine_ab's D_X - D_A - D_B) or of its F(m,n) matrix
    (combine_flexural_ab's D_x / (2 x) - D_A - D_B), from the double tables at the exact
    A and B (:func:`_table_at`). The bound takes each Bessel value at its envelope (the
    tables are accurate to a few eps of that, not of a value next to its zero, which at a
    cutoff f1(B), Q(A) or J_m'(B) is)."""
    Ah, Al, Bh, Bl = _arguments(X, w, r)
    ga0, ga1, ga2 = _table_at(Ah, Al, tab, m)
    gb0, gb1, gb2 = _table_at(Bh, Bl, tab, m)
    x = math.sqrt(X)
    a0, a1, a2 = _envelope(Ah, m, ga0, ga1, ga2)
    b0, b1, b2 = _envelope(Bh, m, gb0, gb1, gb2)
    if m == 0:
        _, D_X, D_A, D_B = combine_ab(x, w, r, ga0, ga1, ga2, gb0, gb1, gb2)
        d = D_X - D_A - D_B
        n = _n_longitudinal(X, Ah, Bh, a0, a1, a2, b0, b1, b2)
    else:
        _, Dx_ab, D_A, D_B = combine_flexural_ab(x, w, r, float(m), ga0, ga1, ga2, gb0, gb1, gb2)
        d = Dx_ab / (2.0 * x) - D_A - D_B
        n = _n_flexural(x, X, Ah, Bh, float(m), a0, a1, a2, b0, b1, b2)
    # SciPy's values, and so the tables', are good to about eps (1 + s / 2) of their
    # envelope (the argument reduction of the phase; measured up to 0.5 s eps for
    # s <= 240), not to a few eps of it
    return d, n * (1.0 + 0.25 * (math.sqrt(abs(Ah)) + math.sqrt(abs(Bh))))


@numba.njit(cache=True)
def _mean_slope(X, w, r, m, tab, t8, w8, t5, w5):
    """(G, its error bound / (LOCAL_ULPS eps) as a term sum, quadrature error): G = the
    mean of D' over [0, X] at fixed w, by Gauss-Legendre."""
    g8 = 0.0
    n8 = 0.0
    for i in range(t8.shape[0]):
        d, n = _d_prime(t8[i] * X, w, r, m, tab)
        g8 += w8[i] * d
        n8 += w8[i] * n
    g5 = 0.0
    for i in range(t5.shape[0]):
        g5 += w5[i] * _d_prime(t5[i] * X, w, r, m, tab)[0]
    return g8, n8, abs(g8 - g5)


@numba.njit(cache=True)
def _taylor_factor(coef, delta):
    """(value, relative rounding / eps, truncation ok) of a factor's Taylor sum."""
    v, a, last = _taylor(coef, delta)
    if v == 0.0:
        return v, math.inf, False
    return v, a / abs(v), last <= _EPS * abs(v)


@numba.njit(cache=True)
def _factors(w, r, tab, zs, cs, zd, cd):
    """(D(w, 0), its relative error / (LOCAL_ULPS eps), truncation ok): the k = 0 value
    B0^2 f1(B0) Q(A0); a factor with a Taylor series (zs > 0, zd > 0) is summed about
    its z0, the other taken from the double table."""
    Ah, Al, Bh, Bl = _arguments(0.0, w, r)  # A0 = r w^2, B0 = w^2, exactly
    if zs > 0.0:
        f1b, rel_b, ok_b = _taylor_factor(cs, (Bh - zs) + Bl)
    else:
        f0b, f1b, f2b = _table_at(Bh, Bl, tab, 0)
        rel_b = (_envelope(Bh, 0, f0b, f1b, f2b)[1] * (1.0 + 0.5 * math.sqrt(Bh)) / abs(f1b)
                 if f1b != 0.0 else math.inf)
        ok_b = True
    if zd > 0.0:
        q, rel_a, ok_a = _taylor_factor(cd, (Ah - zd) + Al)
    else:
        f0a, f1a, f2a = _table_at(Ah, Al, tab, 0)
        q = 2.0 * r * f1a - f0a
        e0, e1, _ = _envelope(Ah, 0, f0a, f1a, f2a)
        rel_a = ((2.0 * r * e1 + e0) * (1.0 + 0.5 * math.sqrt(Ah)) / abs(q)
                 if q != 0.0 else math.inf)
        ok_a = True
    B0 = Bh
    return B0 * B0 * f1b * q, rel_b + rel_a + 4.0, ok_b and ok_a


@numba.njit(cache=True)
def _local_newton(x, w, r, m, form, tab, D0, rel0, rtol, maxiter, ulps, t8, w8, t5, w5):
    """Newton in x at fixed w on D(w, 0) + X G(w, X), D(w, 0) = ``D0`` known to ``rel0``
    eps (relative). Returns (x, D_x, D_w, F, bound, converged): bound the root's relative
    resolution (see the module notes)."""
    bound = math.inf
    F = Dx = Dw = 0.0
    for _ in range(maxiter):
        X = x * x
        if not (r * w * w - X > 0.0 and x > 0.0):  # (the tables' unscaled branch only)
            return x, 0.0, 0.0, 0.0, math.inf, False
        G, nG, qerr = _mean_slope(X, w, r, m, tab, t8, w8, t5, w5)
        F = D0 + X * G
        _, Dx, Dw = det_rod(x, w, r, form, tab)
        if Dx == 0.0 or not math.isfinite(F):
            return x, Dx, Dw, F, math.inf, False
        err = ulps * _EPS * (rel0 * abs(D0) + X * nG) + X * qerr
        bound = err / abs(x * Dx)
        step = F / Dx
        x -= step
        if abs(step) <= max(1e-3 * rtol, bound) * abs(x):
            return x, Dx, Dw, F, bound, True
    return x, Dx, Dw, F, bound, False


def _mp_f_values(z0: float, top: int, dps: int = TAYLOR_DPS):
    """f_0 .. f_top at the double z0 > 0 in mpmath (f_n(z) = J_n(s) / s^n, s^2 = z): the
    series of :func:`pochhammer._mp_bessel.g_set` for f_0, f_1, then the recurrence
    f_{n+1} = (2 n f_n - f_{n-1}) / z."""
    from ._mp_bessel import g_set
    from ._tracer import _mp_context  # (this thread's own: making a context costs 5 ms)

    ctx = _mp_context(dps)
    z = ctx.mpf(z0)
    f = list(g_set(ctx, 0, z)[:2])
    for n in range(1, top):
        f.append((2 * n * f[n] - f[n - 1]) / z)
    return f, ctx


def _coefficients(ctx, d):
    """The doubles (-1/2)^k d[k] / k! (read-only): d[k] the k-th function of the ladder
    f_n' = -f_{n+1} / 2."""
    out = np.empty(len(d))
    t = ctx.mpf(1)
    for k, v in enumerate(d):
        out[k] = float(t * v)
        t = t / (-2 * (k + 1))
    out.flags.writeable = False
    return out


@functools.lru_cache(maxsize=4096)
def shear_taylor(z0: float) -> np.ndarray:
    """Taylor coefficients in (z - z0) of f1(z) = J1(sqrt z) / sqrt z about the double
    z0 (next to a zero j_{1,n}^2): (-1/2)^k f_{1+k}(z0) / k! (f' = -f_{+1} / 2)."""
    f, ctx = _mp_f_values(z0, TAYLOR_TERMS + 1)
    return _coefficients(ctx, [f[1 + k] for k in range(TAYLOR_TERMS)])


@functools.lru_cache(maxsize=4096)
def dilatational_taylor(r: float, z0: float) -> np.ndarray:
    """Taylor coefficients in (z - z0) of Q(z) = 2 r f1(z) - f0(z) about the double z0
    (next to one of its zeros): (-1/2)^k (2 r f_{k+1}(z0) - f_k(z0)) / k!."""
    f, ctx = _mp_f_values(z0, TAYLOR_TERMS + 1)
    rm2 = 2 * ctx.mpf(r)
    return _coefficients(ctx, [rm2 * f[k + 1] - f[k] for k in range(TAYLOR_TERMS)])


@functools.lru_cache(maxsize=256)
def _shear_zeros(count: int) -> np.ndarray:
    return special.jn_zeros(1, count)


def near_zero_taylor(r: float, w: float, dil_zeros_p: np.ndarray):
    """(zs, cs, zd, cd) for w: each factor's z0 and Taylor coefficients if sqrt of its
    argument (w for f1(w^2), w sqrt(r) for Q(r w^2)) is within TAYLOR_RADIUS of a zero
    (z0 = 0.0 and no coefficients otherwise). ``dil_zeros_p``: Q's zeros in p = sqrt(z)
    (sorted)."""
    empty = np.zeros(1)
    zs, cs, zd, cd = 0.0, empty, 0.0, empty
    js = _shear_zeros(2 ** math.ceil(math.log2(w / math.pi + 3.0)))  # (a few sizes cached)
    j = js[int(np.argmin(np.abs(js - w)))]
    if abs(w - j) <= TAYLOR_RADIUS:
        zs = float(j * j)
        cs = shear_taylor(zs)
    p = w * math.sqrt(r)
    if dil_zeros_p.size:
        pd = dil_zeros_p[int(np.argmin(np.abs(dil_zeros_p - p)))]
        if abs(p - pd) <= TAYLOR_RADIUS:
            zd = float(pd * pd)
            cd = dilatational_taylor(float(r), zd)
    return zs, cs, zd, cd


def mp_flexural_k0(r: float, w: float, m: int, dps: int | None = None) -> float:
    """The F(m,n) matrix's determinant at k = 0 (flexural_entries), in mpmath at
    ``dps`` (default D0_DPS) digits: there rows and columns decouple, and it is
    -e32 (e11 e23 - e13 e21), the axial shear factor times the plane-strain one."""
    from ._flexural import flexural_entries, mp_g_set
    from ._tracer import _mp_context

    ctx = _mp_context(D0_DPS if dps is None else dps)
    wm, rm = ctx.mpf(w), ctx.mpf(r)
    ga0, ga1, _ = mp_g_set(ctx, rm * wm * wm, m)
    gb0, gb1, gb2 = mp_g_set(ctx, wm * wm, m)
    e11, _, e13, e21, _, e23, _, e32, _ = flexural_entries(ctx.mpf(0), wm, rm, m, ga0, ga1, gb0, gb1, gb2)
    return float(-e32 * (e11 * e23 - e13 * e21))


#: Roots are solved here only up to x = LOCAL_MAX_X_RATIO * w (k a up to that fraction of
#: omega a / c_s: phase speeds above 6.7 c_s), the range the bounds were calibrated on
#: (around cutoffs); a noisy root beyond it (a cancellation of another kind) is left to
#: mpmath.
LOCAL_MAX_X_RATIO = 0.15
#: Digits of a F(m,n) root's k = 0 value D(w, 0) in mpmath (next to a cutoff it is
#: small: its factors' cancellation costs at most the 16 digits of w).
D0_DPS = 40


def local_root(r: float, tab, x0: float, w: float, rtol: float, maxiter: int, dil_zeros_p: np.ndarray,
               ulps: float | None = None, order: int = 0):
    """The root of a solid rod next to x0 at fixed w, on D(w, 0) + X G(w, X): L(0,n)
    (``order`` 0, r != 1/2), with D(w, 0) from its factors' Taylor series, or F(order,n)
    with D(w, 0) in mpmath (``D0_DPS`` digits, once). ``tab``: the order's table.
    ``ulps``: the bound's scale (default LOCAL_ULPS, LOCAL_F_ULPS).
    Returns (x, dw/dx, backward error, bound, converged)."""
    w = float(w)
    if not 0.0 < x0 <= LOCAL_MAX_X_RATIO * w:
        return float(x0), math.nan, math.inf, math.inf, False
    if ulps is None:
        ulps = LOCAL_ULPS if order == 0 else LOCAL_F_ULPS
    if order == 0:
        zs, cs, zd, cd = near_zero_taylor(r, w, dil_zeros_p)
        D0, rel0, ok = _factors(w, float(r), tab, zs, cs, zd, cd)
        form = FORM_GENERAL
    else:
        D0, rel0, ok = mp_flexural_k0(r, w, int(order)), 4.0, True
        form = FORM_FLEXURAL + int(order)
    if not ok or not math.isfinite(D0):
        return float(x0), math.nan, math.inf, math.inf, False
    x, Dx, Dw, F, bound, ok = _local_newton(float(x0), w, float(r), int(order), form, tab, D0, rel0,
                                            float(rtol), int(maxiter), float(ulps), _T8, _W8, _T5, _W5)
    den = abs(x * Dx) + abs(w * Dw)
    res = abs(F) / den if den > 0.0 else math.inf
    slope = -Dx / Dw if Dw != 0.0 else math.nan
    return x, slope, res, bound, bool(ok and math.isfinite(slope))
