"""The other view of the traced branches: every frequency at given wavenumbers (what an
eigen solver returns), and every zero-group-velocity point.

Both reuse the branches the tracer follows in k (:func:`pochhammer._tracer._trace`): at
fixed k the frequencies of one family are the eigenvalues of a self-adjoint problem,
simple and ordered, so the n-th branch is the n-th frequency. A zero-group-velocity
point is where a branch's slope dw/dx changes sign; the tracer locates each one between
its samples, and it is polished here as the 2-D root of (D, dD/dx) in mpmath.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np

from . import _kernels as K
from ._rod import poisson_ratio_of
from ._torsional import torsional_zeros
from ._tracer import (BACKWARD_TOL, MAX_ITER, NEWTON_TOL, NU_ZERO_TOL, ONE_STEP_NOISE, RTOL,
                      TracerError, _f11_origin_root_w, _f11_start, _f11_start_value, _form, _mp_w, _thin_rescue, _trace,
                      mp_determinant, newton_curvature, noisy_dps, noisy_shift, root_noise)

__all__ = ["ZGV_DPS", "frequencies_dimensionless", "zgv_dimensionless"]

#: Decimal digits of the mpmath polish of each zero-group-velocity point.
ZGV_DPS = 30


def _torsional(x: np.ndarray, cut: np.ndarray):
    w = np.sqrt(x[:, None] ** 2 + cut[None, :] ** 2)
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(w > 0, x[:, None] / np.where(w > 0, w, 1.0), 1.0)
    return w, s, np.ones_like(w, dtype=bool)


def frequencies_dimensionless(r: float, x: np.ndarray, w_max: float, *, order: int = 0,
                              torsional: bool = False, rtol: float = RTOL, eta: float = 0.0):
    """Every branch's w (<= w_max) and dw/dx at each x (>= 0).

    Returns (query, mode, w, slope, converged, residual, cutoffs), one entry per root,
    ordered by query then w; ``mode`` is the rank of w at that x (n of L(0,n), T(0,n),
    F(m,n)); ``cutoffs`` the w at k = 0 of branch n at index n - 1, as ``Roots.cutoffs``.
    """
    if torsional:
        cutoffs = np.concatenate([[0.0], torsional_zeros(eta, w_max)])
        W, S, C = _torsional(x, cutoffs)
        R = np.zeros_like(W)
    else:
        if order == 0 and abs(poisson_ratio_of(r)) < NU_ZERO_TOL:
            r = 0.5
        br, tab = _trace(r, w_max, rtol=rtol, order=order, eta=eta)
        cutoffs = br.cutoffs
        form = _form(r, order, eta)
        nu0 = form in K.NU0_FORMS
        W, S, C = K.family(form).values_at_x(x, br.nodes_x, br.nodes_w, br.nodes_s, br.node_start,
                                             r, form, tab, NEWTON_TOL, MAX_ITER)
        apart = np.zeros(W.shape, dtype=bool)
        R_apart = np.zeros(W.shape)  # backward errors of the roots solved apart
        if order == 1:
            apart[:, 0] = _f11_near_origin(r, x, W, S, C, R_apart, rtol, eta)
        at0 = x == 0.0
        if at0.any():  # the k = 0 values are the exact cutoffs (and the origin)
            start = (br.cutoffs[1:] if nu0 else br.cutoffs)[:W.shape[1]]
            W[at0, :start.size] = start
            S[at0, :start.size] = 0.0
            if order == 0 and not nu0:  # L(0,1) leaves the origin at c_0
                S[at0, 0] = math.sqrt(2.0 * (1.0 + poisson_ratio_of(r)))
            C[at0, :start.size] = True
        if nu0:  # the exact plane-wave line w = sqrt(2) x
            W = np.concatenate([math.sqrt(2.0) * x[:, None], W], axis=1)
            S = np.concatenate([np.full((x.size, 1), math.sqrt(2.0)), S], axis=1)
            C = np.concatenate([np.ones((x.size, 1), dtype=bool), C], axis=1)
            apart = np.concatenate([np.ones((x.size, 1), dtype=bool), apart], axis=1)  # exact
            R_apart = np.concatenate([np.zeros((x.size, 1)), R_apart], axis=1)
        R = np.where(apart, R_apart, _residuals(r, form, tab, x, np.where(apart, np.nan, W)))
        C = C & ~(R > max(BACKWARD_TOL, rtol))
        # roots the double determinant cannot resolve to rtol
        _polish_noisy(r, x, W, S, C, R, apart, form, tab, order, eta, rtol)
        traced = W[:, 1:] if nu0 else W
        for q in range(x.size):  # one symmetry class: branches never cross for k > 0
            v = traced[q][np.isfinite(traced[q]) & (traced[q] <= w_max)]
            if x[q] > 0 and np.any(np.diff(v) <= 0):
                raise TracerError(f"branches are not strictly ordered at k a = {x[q]:.6g}: the "
                                  "traced branches crossed (please report this input)")
    ok = np.isfinite(W) & (W <= w_max)
    q, b = np.nonzero(ok)
    w, s, c, res = W[q, b], S[q, b], C[q, b], R[q, b]
    idx = np.lexsort((w, q))
    q, w, s, c, res = q[idx], w[idx], s[idx], c[idx], res[idx]
    # rank at fixed k: count of roots at the same query below this one
    first = np.searchsorted(q, q, side="left")
    mode = np.arange(q.size) - first + 1
    return q, mode, w, s, c, res, cutoffs


def _polish_noisy(r, x, W, S, C, R, apart, form, tab, order, eta, rtol):
    """Roots (of a pipe or a solid rod) whose double-precision resolution (its bound in x
    at fixed w, as a relative error in w at fixed x) is worse than rtol: a F(1,1) root near
    the origin first on the form over w^2 or w^4 (_f11_origin_root_w), a F(m,n) root of Gazis's 6x6 then
    by Newton in w on the wall's transfer matrix (_thin_rescue), else Newton in w
    in mpmath with the digits the cancellation costs, to a thousandth of rtol (one step
    where the double root is resolved to ONE_STEP_NOISE and its curvature certifies
    the step: _mp_polish's rule, in w); flagged (C False) if that does not converge
    within noisy_shift (NOISY_SHIFT_FACTOR times the double root's bound, at least 1e-12)."""
    q_, b_ = np.nonzero(np.isfinite(W) & ~apart & (x[:, None] > 0))
    noise = root_noise(x[q_], W[q_, b_], r, form, tab) * np.abs(S[q_, b_] * x[q_] / W[q_, b_])
    for q, b, nz in zip(q_[noise > rtol], b_[noise > rtol], noise[noise > rtol]):
        w0 = float(W[q, b])
        shift = noisy_shift(float(nz), 1e-12)
        if order == 1 and b == 0:  # F(1,1) near the origin, first on the form over w^2 (w^4)
            got = _f11_origin_root_w(r, float(x[q]), w0, rtol, MAX_ITER, eta, shift)
            if got is not None:
                W[q, b], S[q, b], R[q, b] = got
                C[q, b] = apart[q, b] = True
                continue
        if K.gazis_pipe_f(form):  # first on the transfer matrix
            got = _thin_rescue(r, eta, order, float(x[q]), w0, float(nz), rtol, in_w=True)
            if got is not None:
                W[q, b], S[q, b], R[q, b] = got
                C[q, b] = apart[q, b] = True
                continue
        curv = newton_curvature(float(x[q]), w0, r, form, tab, in_w=True) if nz <= ONE_STEP_NOISE else None
        wm, sm, ok = _mp_w(float(x[q]), w0, r, noisy_dps(nz), order, eta=eta, tol=1e-3 * rtol,
                           curvature=curv)
        if ok and abs(wm - w0) <= shift * w0:
            W[q, b], S[q, b], R[q, b], C[q, b] = wm, sm, 0.0, True
            apart[q, b] = True
        else:
            C[q, b] = False


def _f11_near_origin(r, x, W, S, C, R, rtol, eta=0.0):
    """F(1,1) below the x where the double determinant is trusted: by Newton in w on the
    determinant with its factor in w divided out (_f11_origin_root_w) where that resolves
    it to rtol, else in mpmath (to a thousandth of rtol, where the double residual would
    be noise).
    Returns the mask of x so solved."""
    low = (x > 0.0) & (x < _f11_start(r, eta)[0][-1])
    for q in np.flatnonzero(low):
        guess, _ = _f11_start_value(r, float(x[q]), eta)
        got = _f11_origin_root_w(r, float(x[q]), max(guess, 1e-300), rtol, MAX_ITER, eta)
        if got is not None:
            W[q, 0], S[q, 0], R[q, 0] = got
            C[q, 0] = True
            continue
        W[q, 0], S[q, 0], C[q, 0] = _mp_w(float(x[q]), max(guess, 1e-300), r, 60, 1, eta=eta, tol=1e-3 * rtol)
        R[q, 0] = 0.0
    return low


def _residuals(r, form, tab, x, W):
    """Backward error |D| / (|x D_x| + |w D_w|) of every finite entry (0 at x = 0)."""
    R = np.zeros_like(W)
    det3 = K.family(form).det3
    for q, b in zip(*np.nonzero(np.isfinite(W) & (x[:, None] > 0))):
        R[q, b] = K._backward_error(x[q], W[q, b], *det3(x[q], W[q, b], r, form, tab))
    if form in K.NU0_FORMS:
        R[:, 0] = 0.0  # the closed-form line
    return R


def zgv_dimensionless(r: float, w_max: float, *, order: int = 0, dps: int = ZGV_DPS,
                      eta: float = 0.0):
    """Every zero-group-velocity point with w <= w_max: (mode, x, w), ascending in w.

    Each is the root of D = dD/dx = 0 polished at ``dps`` digits from the tracer's
    location; ``mode`` is its rank at its k.
    """
    if order == 0 and abs(poisson_ratio_of(r)) < NU_ZERO_TOL:
        r = 0.5
    form = _form(r, order, eta)
    br, _ = _trace(r, w_max, rtol=RTOL, order=order, eta=eta)
    out = []
    for b in range(br.node_start.size - 1):
        sl = slice(br.node_start[b], br.node_start[b + 1])
        nx, nw, ns = br.nodes_x[sl], br.nodes_w[sl], br.nodes_s[sl]
        for i in np.flatnonzero((ns == 0.0) & (nx > 0.0)):
            x, w = _polish_zgv(r, float(nx[i]), float(nw[i]), order, dps, eta)
            if w <= w_max:
                # rank at this k: the branch index, plus the plane-wave line if it is below
                mode = b + 1 + int(form in K.NU0_FORMS and math.sqrt(2.0) * x < w)
                out.append((mode, x, w))
    out.sort(key=lambda t: t[2])
    return out


def _polish_zgv(r, x0, w0, order, dps, eta=0.0):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    rm = ctx.mpf(r)
    # findroot's tolerance is absolute: scale both equations by the size of D's
    # derivatives at the start (a constant, so the root is unchanged; a pipe's 6x6 is
    # far larger than a rod's 2x2 or 3x3)
    _, Dx0, Dw0 = mp_determinant(ctx.mpf(x0), ctx.mpf(w0), rm, ctx, order, eta)
    scale = 1 / (abs(x0 * Dx0) + abs(w0 * Dw0))

    def eqs(x, w):
        D, Dx, Dw = mp_determinant(x, w, rm, ctx, order, eta)
        return D * scale, Dx * scale

    try:
        sol = ctx.findroot(eqs, (ctx.mpf(x0), ctx.mpf(w0)), tol=ctx.mpf(10) ** (-2 * dps + 10))
    except (ValueError, ZeroDivisionError) as exc:
        raise TracerError(f"the zero-group-velocity point near k a = {x0:.6g}, omega a/c_s = "
                          f"{w0:.6g} did not converge in mpmath ({exc})") from None
    x, w = float(sol[0]), float(sol[1])
    if abs(x - x0) > 1e-6 * x0 or abs(w - w0) > 1e-6 * w0:
        raise TracerError(f"the zero-group-velocity point near k a = {x0:.6g}, omega a/c_s = "
                          f"{w0:.6g} moved to ({x:.6g}, {w:.6g}) in mpmath: not trusted")
    return x, w
