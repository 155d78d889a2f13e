"""A pipe's L(0,n) roots next to a cutoff, resolved without a full mpmath polish.

The pipe's determinant (pochhammer._pipe_longitudinal, Gazis 1959, in the fundamental
basis) is an entire, even function of x = k b, so the identity the solid rod's roots use
next to a cutoff (pochhammer._cutoff_local) holds for it as well:

    D(w, X) = D(w, 0) + X * G(w, X),        G(w, X) = int_0^1 D'(w, t X) dt,

X = x^2, D' = dD/dX at fixed w. At k = 0 the matrix decouples (the P field's sigma_rr
rows from the SV field's sigma_rz rows), and

    D(w, 0) = w^4 q1(B0) R(A0),   R = w^2 (w^2 y2 + 2 y2') - (2 / a)(w^2 y1 + 2 A0 y1'/A0)

with A0 = r w^2, B0 = w^2 (y1, y2 the fundamental solutions at r = a, taken at the outer
surface): q1 = y1'(1) / B is the axial shear factor J1(beta a) Y1(beta b) - J1(beta b)
Y1(beta a) in another normalisation, R the radial (dilatational) 2x2 (the cutoffs' two
families). Next to a cutoff one of them is small and keeps only the absolute accuracy of
the double tables; it is evaluated in mpmath at the double w (about 0.5 ms, against 3-5 ms
for a polish of the whole 4x4), the other one in double where its own bound allows. G is
the mean slope of D over [0, X], a Gauss-Legendre sum of D' = D_x / (2 x) from the double
table, which does not vanish at a simple cutoff, so its rounding is not amplified by the
1 / k^2 of the root's conditioning.

G's rounding bound: D_x is affine in each of the 16 values of the table (8 per field: each
value enters one column and its derivative), so its sensitivity to a value is an exact
difference, D_x(v + env) - D_x(v); each sensitivity is weighted by what the table's value
is good to (:data:`VALUE_TABLE_ULPS`, :data:`DERIVATIVE_TABLE_ULPS` units of eps of an
envelope of the oscillating value, measured against mpmath), plus the rounding of the
argument c. A root whose bound does not meet rtol is left to the mpmath polish.

References
----------
D. C. Gazis, J. Acoust. Soc. Am. 31 (1959) 568-578 (the frequency equation and its k = 0
factors).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._cutoff_local import _EPS, _T5, _T8, _W5, _W8, LOCAL_MAX_X_RATIO  # the same Gauss rules
from ._pipe_longitudinal import _HEADER, combine_pipe_l, fundamental_values_mp, pipe_det, pipe_values

__all__ = ["PIPE_LOCAL_ULPS", "VALUE_TABLE_ULPS", "DERIVATIVE_TABLE_ULPS", "K0_DPS", "FACTOR_DOUBLE_REL",
           "k0_factors_mp", "local_pipe_root"]

#: What the pipe table's values (y1, y1'/c, y2, y2' at r = 1) and their c-derivatives are
#: good to, in units of eps (1 + s / 2) of their envelope (s = sqrt|c|; the envelope of a
#: value v: |v| + |dv/ds| / ((1 - a) max(s, 1)), of its derivative dv/dc: |dv/dc| +
#: envelope(v) / (2 max(s, 1))). Measured against _fundamental_mp at 40 digits (2500 points,
#: eta 0.1-0.95, s to 100): at most 85 and 450 units; taken as 1.5x and 1.5x that.
VALUE_TABLE_ULPS = 130.0
DERIVATIVE_TABLE_ULPS = 700.0
#: Scale of a root's resolution bound here (multiplies the parts above and D(w, 0)'s own).
#: Calibrated against the independent Gazis oracle (tests/pochhammer/pipe_oracle.py,
#: mpmath's own Bessel functions in J/Y columns): 600 roots of random pipes (nu -0.9 to
#: 0.49, eta 0.1 to 0.9, cutoffs below w = 80, w / w_c - 1 = +-1e-10 to 3e-2, k b up to
#: LOCAL_MAX_X_RATIO w): the largest error was 0.31 of the bound (median 0.007), the
#: errors themselves up to 1.7e-12 (G from the table is no better there). At rtol = 1e-12
#: it refused about half of them (to mpmath).
PIPE_LOCAL_ULPS = 0.8
#: mpmath digits of a k = 0 factor evaluated at the double w (next to its zero it cancels
#: to about |w - w_c| / w_c: at most the 16 digits of w).
K0_DPS = 36
#: A k = 0 factor is taken from the double table when its own relative bound is at most
#: this fraction of rtol; otherwise (next to its zero) in mpmath. (D(w, 0)'s error enters
#: a root's bound as PIPE_LOCAL_ULPS err0 / |x D_x|, about half its relative error: at
#: this fraction it takes at most a twentieth of rtol.)
FACTOR_DOUBLE_REL = 0.1


@numba.njit(cache=True)
def _value_errors(c, v, wall):
    """(envelopes, errors / eps) of the 8 fundamental values of one field at c (mode 0):
    the table's accuracy (VALUE_TABLE_ULPS, DERIVATIVE_TABLE_ULPS of the envelope,
    times 1 + s / 2) and, for the values, the rounding of c itself (eps |c| |dv/dc|)."""
    s = math.sqrt(abs(c))
    sc = max(s, 1.0)
    grow = 1.0 + 0.5 * s
    env = np.empty(8)
    err = np.empty(8)
    for j in range(4):
        e = abs(v[j]) + 2.0 * s * abs(v[4 + j]) / (wall * sc)
        ed = abs(v[4 + j]) + e / (2.0 * sc)
        env[j] = e
        env[4 + j] = ed
        err[j] = VALUE_TABLE_ULPS * grow * e + 2.0 * abs(c) * abs(v[4 + j])
        err[4 + j] = DERIVATIVE_TABLE_ULPS * grow * ed
    return env, err


@numba.njit(cache=True)
def _tup(q):
    return (q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7])


@numba.njit(cache=True)
def _d_prime(X, w, r, a, tab, with_bound):
    """(D', its rounding bound / eps, ok) at X and w: D' = D_x / (2 x) of the pipe's
    L(0,n) determinant from its table; ok False where a field is not in the fundamental
    basis (the identity needs one function along [0, X])."""
    x = math.sqrt(X)
    cA = r * w * w - X
    cB = w * w - X
    mA, tA, vA = pipe_values(cA, tab)
    mB, tB, vB = pipe_values(cB, tab)
    if mA != 0 or mB != 0:
        return math.nan, math.inf, False
    _, Dx, _ = combine_pipe_l(x, w, r, a, 0, tA, vA, 0, tB, vB)
    d = Dx / (2.0 * x)
    if not with_bound:
        return d, 0.0, True
    wall = 1.0 - a
    n = 0.0
    for field in range(2):
        c = cA if field == 0 else cB
        v = vA if field == 0 else vB
        env, err = _value_errors(c, v, wall)
        q = np.empty(8)
        for j in range(8):
            q[j] = v[j]
        for j in range(8):
            if env[j] == 0.0:
                continue
            q[j] = v[j] + env[j]
            if field == 0:
                _, Dx2, _ = combine_pipe_l(x, w, r, a, 0, tA, _tup(q), 0, tB, vB)
            else:
                _, Dx2, _ = combine_pipe_l(x, w, r, a, 0, tA, vA, 0, tB, _tup(q))
            q[j] = v[j]
            # (D_x is affine in each value: the difference is its sensitivity times env)
            n += abs(Dx2 - Dx) * (err[j] / env[j])
    # the 4x4's own arithmetic: a few units of its terms, which the sensitivities to the
    # values at their envelopes exceed
    return d, n / (2.0 * x), True


@numba.njit(cache=True)
def _gauss(X, w, r, a, tab, t, wt, with_bound):
    """(sum of wt D' at t X, the same of D's rounding bounds / eps, ok) over one rule."""
    g = 0.0
    n = 0.0
    for i in range(t.shape[0]):
        d, e, ok = _d_prime(t[i] * X, w, r, a, tab, with_bound)
        if not ok:
            return math.nan, math.inf, False
        g += wt[i] * d
        n += wt[i] * e
    return g, n, True


@numba.njit(cache=True)
def _mean_slope(X, w, r, a, tab, t8, w8, t5, w5, with_bound):
    """(G, its rounding bound / eps, quadrature error, ok): G the mean of D' over [0, X]
    at fixed w by Gauss-Legendre (the quadrature error from the difference to t5's rule,
    only ``with_bound``)."""
    g8, n8, ok = _gauss(X, w, r, a, tab, t8, w8, with_bound)
    if not ok:
        return math.nan, math.inf, math.inf, False
    if not with_bound:
        return g8, 0.0, 0.0, True
    g5, _, ok = _gauss(X, w, r, a, tab, t5, w5, False)
    if not ok:
        return math.nan, math.inf, math.inf, False
    return g8, n8, abs(g8 - g5), True


@numba.njit(cache=True)
def _bound(ulps, err0, X, nG, qerr, den):
    """A root's relative bound: D(w, 0)'s error ``err0`` and G's rounding (``nG`` / eps)
    scaled by ``ulps``, plus G's quadrature error, over |x D_x| (``den``)."""
    return (ulps * (err0 + _EPS * X * nG) + X * qerr) / den


@numba.njit(cache=True)
def _local_newton(x, w, r, tab, D0, err0, rtol, maxiter, ulps, t8, w8, t5, w5):
    """Newton in x at fixed w on D(w, 0) + X G(w, X), with D(w, 0) = ``D0`` good to
    ``err0`` (absolute), until a step is below max(rtol / 1000, the bound) relative (the
    rounding of G stops it near there). Returns (x, D_x, D_w, F, bound, converged), the
    bound evaluated where it starts and where it stops."""
    a = tab[0, _HEADER, 0, 0]
    F = Dx = Dw = 0.0
    bound = math.inf
    for it in range(maxiter):
        X = x * x
        if not (r * w * w - X > 0.0 and x > 0.0):
            return x, 0.0, 0.0, 0.0, math.inf, False
        G, nG, qerr, ok = _mean_slope(X, w, r, a, tab, t8, w8, t5, w5, it == 0)
        F = D0 + X * G
        _, Dx, Dw = pipe_det(x, w, r, tab, False)
        if not ok or Dx == 0.0 or not math.isfinite(F):
            return x, Dx, Dw, F, math.inf, False
        if it == 0:
            bound = _bound(ulps, err0, X, nG, qerr, abs(x * Dx))
        step = F / Dx
        x -= step
        if abs(step) <= max(1e-3 * rtol, bound) * abs(x):
            X = x * x
            G, nG, qerr, ok = _mean_slope(X, w, r, a, tab, t8, w8, t5, w5, True)
            if not ok:
                return x, Dx, Dw, F, math.inf, False
            bound = _bound(ulps, err0, X, nG, qerr, abs(x * Dx))
            return x, Dx, Dw, F, bound, True
    return x, Dx, Dw, F, math.inf, False


@numba.njit(cache=True)
def _slope_bound(x, w, r, tab, ulps, t8, w8, t5, w5):
    """The part of a root's bound that G's rounding and quadrature give at x (relative):
    where it alone exceeds rtol the root is refused before D(w, 0) is paid for."""
    a = tab[0, _HEADER, 0, 0]
    X = x * x
    if not (r * w * w - X > 0.0 and x > 0.0):
        return math.inf
    _, nG, qerr, ok = _mean_slope(X, w, r, a, tab, t8, w8, t5, w5, True)
    _, Dx, _ = pipe_det(x, w, r, tab, False)
    den = abs(x * Dx)
    if not ok or not den > 0.0:
        return math.inf
    return _bound(ulps, 0.0, X, nG, qerr, den)


def _factors_double(w: float, r: float, tab):
    """(q1(B0), its error, R(A0), its error) from the double table (errors absolute, with
    the table's value errors of _value_errors)."""
    a = float(tab[0, _HEADER, 0, 0])
    w2 = w * w
    cA = r * w2
    mA, _, vA = pipe_values(cA, tab)
    mB, _, vB = pipe_values(w2, tab)
    _, eA = _value_errors(cA, vA, 1.0 - a)
    _, eB = _value_errors(w2, vB, 1.0 - a)
    y1, q1, y2, p2 = vA[:4]
    R = w2 * (w2 * y2 + 2.0 * p2) - (2.0 / a) * (w2 * y1 + 2.0 * cA * q1)
    err_R = _EPS * (w2 * (w2 * eA[2] + 2.0 * eA[3]) + (2.0 / a) * (w2 * eA[0] + 2.0 * cA * eA[1])
                    + 4.0 * (w2 * (w2 * abs(y2) + 2.0 * abs(p2)) + (2.0 / a) * (w2 * abs(y1) + 2.0 * cA * abs(q1))))
    return float(vB[1]), _EPS * float(eB[1]), float(R), float(err_R)


def k0_factors_mp(w: float, r: float, eta: float, dps: int = K0_DPS, shear: bool = True,
                  radial: bool = True):
    """(q1(B0), R(A0)) at the double w in mpmath at ``dps`` digits, as floats (NaN for a
    factor not asked for: each costs two mpmath Bessel pairs, about 0.35 ms): the pipe's
    L(0,n) k = 0 factors (module notes), D(w, 0) = w^4 q1 R."""
    from ._tracer import _mp_context

    ctx = _mp_context(dps)
    wm, am = ctx.mpf(w), ctx.mpf(eta)
    w2 = wm * wm
    q, R = math.nan, math.nan
    if shear:
        q = float(fundamental_values_mp(ctx, w2, am)[1])
    if radial:
        cA = ctx.mpf(r) * w2
        y1, q1, y2, p2 = fundamental_values_mp(ctx, cA, am)
        R = float(w2 * (w2 * y2 + 2 * p2) - (2 / am) * (w2 * y1 + 2 * cA * q1))
    return q, R


def _k0_value(w: float, r: float, eta: float, tab, rtol: float):
    """(D(w, 0), its absolute error): each factor from the double table where its bound is
    within FACTOR_DOUBLE_REL rtol, else in mpmath (to about 1e-20 relative)."""
    qb, e_qb, R, e_R = _factors_double(w, r, tab)
    need_q = not (e_qb <= FACTOR_DOUBLE_REL * rtol * abs(qb))
    need_R = not (e_R <= FACTOR_DOUBLE_REL * rtol * abs(R))
    if need_q or need_R:
        q_mp, R_mp = k0_factors_mp(w, r, eta, shear=need_q, radial=need_R)
        if need_q:
            qb, e_qb = q_mp, 4.0 * _EPS * abs(q_mp)
        if need_R:
            R, e_R = R_mp, 4.0 * _EPS * abs(R_mp)
    w4 = w ** 4
    D0 = w4 * qb * R
    return D0, w4 * (e_qb * abs(R) + abs(qb) * e_R) + 4.0 * _EPS * abs(D0)


def local_pipe_root(r: float, eta: float, tab, x0: float, w: float, rtol: float, maxiter: int,
                    ulps: float = PIPE_LOCAL_ULPS):
    """The pipe's L(0,n) root next to x0 at fixed w (r != 1/2: the nu = 0 form is not
    served), on D(w, 0) + X G(w, X). Returns (x, dw/dx, backward error, bound, converged);
    only up to x = LOCAL_MAX_X_RATIO w, the calibrated range, and refused (bound: G's part)
    before D(w, 0)'s mpmath factors are paid for where G's part of the bound alone
    exceeds rtol (the mpmath polish then takes the root; W5 18.4 ms against 22.0 without
    this check first)."""
    w = float(w)
    if not 0.0 < x0 <= LOCAL_MAX_X_RATIO * w:
        return float(x0), math.nan, math.inf, math.inf, False
    # (x0 is within the noise of the root, over which G's part of the bound hardly changes)
    g_part = _slope_bound(float(x0), w, float(r), tab, float(ulps), _T8, _W8, _T5, _W5)
    if not g_part <= rtol:
        return float(x0), math.nan, math.inf, g_part, False
    D0, err0 = _k0_value(w, float(r), float(eta), tab, float(rtol))
    if not math.isfinite(D0):
        return float(x0), math.nan, math.inf, math.inf, False
    x, Dx, Dw, F, bound, ok = _local_newton(float(x0), w, float(r), tab, D0, err0, float(rtol),
                                            int(maxiter), float(ulps), _T8, _W8, _T5, _W5)
    den = abs(x * Dx) + abs(w * Dw)
    res = abs(F) / den if den > 0.0 else math.inf
    slope = -Dx / Dw if Dw != 0.0 else math.nan
    return x, slope, res, bound, bool(ok and math.isfinite(slope))
