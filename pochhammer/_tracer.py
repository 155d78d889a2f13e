"""Root tracer for L(0,n): cutoffs, branch continuation, root queries, mpmath polish.

All tolerances are named module-level defaults (dimensionless unless said otherwise).
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import mpmath
import numpy as np
from scipy import special
from scipy.optimize import brentq

from . import _kernels as K
from ._bessel_table import bessel_table
from ._determinant import combine
from .progress import Progress
from ._rod import poisson_ratio_of
from .checks import as_float_array, require_integer, require_positive

__all__ = ["TracerError", "RTOL", "NEWTON_TOL", "PREDICTOR_TOL", "GAP_FRACTION",
           "MAX_STEP", "MIN_STEP", "INCLUDE_FACTOR", "MPMATH_MAX_SHIFT", "NU_ZERO_TOL",
           "BACKWARD_TOL", "Roots",
           "cutoffs_dimensionless", "solve_roots"]

#: Default relative tolerance on the wavenumber k of every returned root.
RTOL = 1e-12
#: Relative tolerance of the inner Newton iteration in w = omega a / c_s at fixed k.
NEWTON_TOL = 1e-14
#: Continuation: largest accepted predictor-corrector distance in w (controls the
#: step, and so how good the interpolated first guesses of the root queries are).
PREDICTOR_TOL = 1e-4
#: Continuation: the corrector may move at most this fraction of the distance to the
#: neighbouring branch (guards against jumping to it at a near-crossing).
GAP_FRACTION = 0.2
#: Largest and smallest continuation step in x = k a.
MAX_STEP = 0.1
MIN_STEP = 1e-13
#: Branches whose cutoff lies below INCLUDE_FACTOR * w_max + 1 are traced, so that a
#: backward-wave branch whose cutoff is above the highest frequency asked for, but whose
#: zero-group-velocity minimum is below it, is not missed.
INCLUDE_FACTOR = 1.25
#: For |nu| below this the exact nu = 0 factorisation is traced instead. Near nu = 0 the
#: plane-wave line omega = c_p k crosses the other branches with gaps of order nu; below
#: about 3e-14 they cannot be told apart in double precision, while the roots of the
#: nu = 0 form differ from the true ones by O(nu) relative (a backward error of about
#: nu / 4), below RTOL. The general form is tested robust from 1e-13 up.
NU_ZERO_TOL = 1e-13
#: Iteration cap of every Newton iteration (the continuation's, and by default each root
#: query's and each mpmath polish's: ``maxiter`` of :func:`solve_roots`).
MAX_ITER = 60
#: mpmath polish: a root that moves by more than this relative amount is not trusted
#: (it would have converged to another root) and is reported as not converged.
MPMATH_MAX_SHIFT = 1e-6
#: A root is accepted only if its backward error |D| / (|k D_k| + |omega D_omega|) is at
#: most max(BACKWARD_TOL, rtol): however its iteration ended, a point where the
#: determinant is not small is not a root (good roots have about 1e-16).
BACKWARD_TOL = 1e-10
#: Largest memory (bytes) one call may plan for: the continuation stores every branch at
#: every step (about 16 bytes x steps x branches, growing as (omega a/c_s)^2) plus the
#: roots. A call whose estimate exceeds it is refused up front with the numbers.
MEMORY_LIMIT = 2 * 2**30
#: At w = omega a / c_s below this only L(0,1) exists and the products of the
#: determinant's terms (x^2 w^2 ~ w^4) would underflow; the root there is the
#: Rayleigh-Love series x = w / (c_0/c_s (1 - nu^2 x^2 / 4)), whose O(x^4) remainder is
#: below 1e-200 relative (the continuation is accurate to 1e-14 down to w = 1e-80).
W_SERIES = 1e-60
#: A double-precision root that did not meet rtol but whose backward error is below
#: RESCUE_BACKWARD (so it is near a root, held back by rounding noise) is polished at
#: RESCUE_DPS digits in mpmath before it is flagged.
RESCUE_BACKWARD = 1e-6
RESCUE_DPS = 30
#: ... and whose slope dw/dx (= c_g/c_s) moves by at most this under the polish.
RESCUE_SLOPE_TOL = 1e-4

_STATUS_TEXT = {
    K.STATUS_CAPACITY: "ran out of sample storage",
    K.STATUS_STEP_UNDERFLOW: "could not separate two branches (step below MIN_STEP)",
    K.STATUS_RUNAWAY: "a branch never left the frequency window",
}


class TracerError(RuntimeError):
    """The tracer could not guarantee a complete, unjumped set of roots."""


def _cutoff_family_alpha(r: float, w_limit: float) -> np.ndarray:
    """Roots of 2 J1(p)/p - J0(p)/r = 0 (p = alpha a = w sqrt(r)), as w <= w_limit."""
    p_max = w_limit * math.sqrt(r)
    if p_max <= 0:
        return np.empty(0)

    def g(p):
        return 2.0 * special.j1(p) / p - special.j0(p) / r

    # Roots of g are about pi apart; a 0.05 grid cannot hold two in one cell.
    grid = np.arange(1e-3, p_max + 0.05, 0.05)
    vals = g(grid)
    idx = np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]
    roots = [brentq(g, grid[i], grid[i + 1], xtol=1e-15, rtol=8.9e-16) for i in idx]
    return np.asarray([p / math.sqrt(r) for p in roots if p <= p_max])


def cutoffs_dimensionless(r: float, w_limit: float) -> np.ndarray:
    """Exact cutoffs w = omega a / c_s of L(0,2), L(0,3), ... up to ``w_limit``.

    At k = 0 the determinant factorises into ``J1(w) = 0`` and
    ``2 J1(p) - p J0(p) / r = 0`` with ``p = w sqrt(r)`` (the frequency equation at k = 0).
    """
    n = int(w_limit / math.pi) + 3
    fam_beta = special.jn_zeros(1, n)
    fam_beta = fam_beta[fam_beta <= w_limit]
    return np.sort(np.concatenate([fam_beta, _cutoff_family_alpha(r, w_limit)]))


def _branch_estimate(r: float, w_max: float) -> tuple:
    """(branches traced, initial samples per branch) for frequencies up to w_max: the
    cutoffs of both k = 0 families are about pi / 1 and pi / sqrt(r) apart in w. The
    sample count is the continuation's first storage size (``_trace``)."""
    w_inc = INCLUDE_FACTOR * w_max + 1.0
    return int(w_inc * (1.0 + math.sqrt(r)) / math.pi) + 3, 4096 + int(200 * w_inc)


@dataclass(frozen=True)
class _Branches:
    """Traced branches as monotone node sets (dimensionless)."""

    r: float
    w_max: float
    nodes_x: np.ndarray
    nodes_w: np.ndarray
    nodes_s: np.ndarray
    node_start: np.ndarray
    cutoffs: np.ndarray  # w at x = 0 of every traced branch (0 for L(0,1))


def _form(r: float) -> int:
    """nu = 0 exactly (r = 1/2) has an exact plane-wave factor that crosses every branch."""
    return K.FORM_NU0 if r == 0.5 else K.FORM_GENERAL


def _trace(r: float, w_max: float, *, rtol: float):
    nu = poisson_ratio_of(r)
    form = _form(r)
    w_inc = INCLUDE_FACTOR * w_max + 1.0
    cut = cutoffs_dimensionless(r, w_inc)
    if form == K.FORM_NU0:
        # the branch through the origin is the plane-wave line, handled in closed form
        w_start = cut
        slope_start = np.zeros_like(w_start)
    else:
        w_start = np.concatenate([[0.0], cut])
        slope_start = np.zeros_like(w_start)
        slope_start[0] = math.sqrt(2.0 * (1.0 + nu))  # c_0/c_s: L(0,1) leaves the origin at c_0
    if w_start.size == 0:  # nu = 0 below the first cutoff: only the plane-wave line
        empty = np.empty(0)
        return _Branches(r, w_max, empty, empty, empty, np.zeros(1, dtype=np.int64),
                         np.concatenate([[0.0], cut])), bessel_table(1.0)
    w_drop = w_max * (1.0 + 1e-12) + 1e-12
    # L(0,1) phase speed stays above ~0.8 c_R >= 0.7 c_s, so every branch has left
    # [0, w_drop] well before x_cap; reaching it is reported as a failure, not hidden.
    x_cap = 2.0 * w_inc / 0.7 + 2.0
    tab = bessel_table(1.5 * max(x_cap, w_inc) + 4.0)
    _, cap = _branch_estimate(r, w_max)
    for _ in range(6):
        if 16.0 * cap * w_start.size > MEMORY_LIMIT:
            raise TracerError(f"tracing {w_start.size} branches to omega a/c_s = {w_max:.6g} "
                              f"would need more than MEMORY_LIMIT = {MEMORY_LIMIT / 2**30:.3g} GiB")
        status, count, xs, W, S, end = K.trace(
            r, form, w_start, slope_start, w_drop, 1e-3, MAX_STEP, MIN_STEP, PREDICTOR_TOL,
            GAP_FRACTION, NEWTON_TOL, MAX_ITER, cap, x_cap, tab)
        if status != K.STATUS_CAPACITY:
            break
        cap *= 4
    if status != K.STATUS_OK:
        x = xs[count - 1]
        act = W[count - 1][np.isfinite(W[count - 1])]
        raise TracerError(f"tracing failed: {_STATUS_TEXT.get(status, status)} at x = k a = {x:.6g}"
                          f" (branch values w = omega a/c_s = {np.array2string(act, precision=6)})")
    nx, nw, ns, starts = [], [], [], [0]
    for b in range(w_start.size):
        bx, bw, bs, ok = K.branch_nodes(xs, W[:, b], S[:, b], int(end[b]), r, form, tab, rtol,
                                        NEWTON_TOL, MAX_ITER)
        if not ok:
            raise TracerError(f"could not locate a zero-group-velocity point of traced branch {b + 1}"
                              f" (starting at omega a/c_s = {w_start[b]:.6g}) within k a <= {bx[-1]:.6g}")
        nx.append(bx)
        nw.append(bw)
        ns.append(bs)
        starts.append(starts[-1] + bx.size)
    return _Branches(r, w_max, np.concatenate(nx), np.concatenate(nw), np.concatenate(ns),
                     np.asarray(starts, dtype=np.int64), np.concatenate([[0.0], cut])), tab


@dataclass(frozen=True)
class Roots:
    """Every root at a set of dimensionless frequencies.

    One entry per root: ``query`` (index into the frequencies asked for), ``mode``
    (n of L(0,n)), ``x`` (k a), ``w`` (omega a / c_s), ``slope`` (dw/dx = c_g/c_s),
    ``converged``, ``residual`` (backward error |D| / (|k D_k| + |omega D_omega|)) and
    ``reason`` (why a root is not converged; "" where it is).
    """

    query: np.ndarray
    mode: np.ndarray
    x: np.ndarray
    w: np.ndarray
    slope: np.ndarray
    converged: np.ndarray
    residual: np.ndarray
    cutoffs: np.ndarray
    reason: np.ndarray


def _mp_bessel_set(ctx, z):
    if z == 0:
        return ctx.mpf(1), ctx.mpf(1) / 2, ctx.mpf(1) / 8
    if z > 0:
        s = ctx.sqrt(z)
        return ctx.besselj(0, s), ctx.besselj(1, s) / s, ctx.besselj(2, s) / z
    s = ctx.sqrt(-z)
    return ctx.besseli(0, s), ctx.besseli(1, s) / s, ctx.besseli(2, s) / (s * s)


def mp_determinant(x, w, r, ctx=None):
    """(D, D_x, D_w) unscaled, in the mpmath context ``ctx`` (default: mpmath's own)."""
    ctx = mpmath.mp if ctx is None else ctx
    x, w, r = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r)
    fa = _mp_bessel_set(ctx, r * w * w - x * x)
    fb = _mp_bessel_set(ctx, w * w - x * x)
    return combine(x, w, r, *fa, *fb)


_MP_LOCAL = threading.local()


def _mp_polish(x: float, w: float, r: float, dps: int, maxiter: int = MAX_ITER,
               tol: float | None = None):
    """Newton in x at fixed w at ``dps`` digits, until a step is below ``tol`` relative
    (default 10^(3 - dps)). Returns (x, dw/dx, converged, residual).

    It works in a private mpmath context of this thread's own (made once per thread:
    making one costs more than a polish), so the precision of mpmath's global context,
    which other threads may be using, is never changed.
    """
    ctx = getattr(_MP_LOCAL, "ctx", None)
    if ctx is None:
        ctx = _MP_LOCAL.ctx = mpmath.MPContext()
    ctx.dps = dps
    xm, wm, rm = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r)
    tol = ctx.mpf(10) ** (-dps + 3) if tol is None else ctx.mpf(tol)
    ok = False
    for _ in range(maxiter):
        D, Dx, Dw = mp_determinant(xm, wm, rm, ctx)
        if Dx == 0:
            break
        step = D / Dx
        xm -= step
        if abs(step) <= tol * abs(xm):
            ok = True
            break
    D, Dx, Dw = mp_determinant(xm, wm, rm, ctx)
    den = abs(xm * Dx) + abs(wm * Dw)
    res = float(abs(D) / den) if den else 0.0
    moved = abs(float(xm) - x) > MPMATH_MAX_SHIFT * max(abs(x), 1e-300)
    return float(xm), float(-Dx / Dw), ok and not moved, res


def _add_plane_wave(w, br, tab, query, mode, x, slope, conv, res):
    """nu = 0: add the exact line w = sqrt(2) x and number all roots by their rank at fixed k.

    Ranking at fixed k is the labelling the nu -> 0+ limit gives (there the crossings are
    avoided), so L(0,1) follows the line up to its first crossing and then tends to c_R.
    """
    sq2 = math.sqrt(2.0)
    # a traced root lies above the line (gets one more rank) where its phase speed < c_p
    mode = mode + (sq2 * x < w[query]).astype(np.int64)
    xl = w / sq2
    below = np.zeros(w.size, dtype=np.int64)
    for b in range(br.node_start.size - 1):
        nx = br.nodes_x[br.node_start[b]:br.node_start[b + 1]]
        nw = br.nodes_w[br.node_start[b]:br.node_start[b + 1]]
        for i in np.flatnonzero(xl <= nx[-1]):  # beyond its last node a branch is above w_max
            guess = float(np.interp(xl[i], nx, nw))
            wb, ok, _, _ = K.newton_w(xl[i], guess, br.r, K.FORM_NU0, tab, NEWTON_TOL, MAX_ITER)
            below[i] += (wb if ok else guess) < w[i]
    query = np.concatenate([query, np.arange(w.size)])
    mode = np.concatenate([mode, below])
    x = np.concatenate([x, xl])
    slope = np.concatenate([slope, np.full(w.size, sq2)])
    # Exactly at a crossing the line and the branch share (k, omega) and each ranks the
    # other as not below it, so both get one label. The limit from below the crossing
    # (where the steeper line is the lower branch) gives the line n and the branch n + 1.
    # (Two roots of one backward-wave branch share a label too, but not their k.)
    order = np.lexsort((-slope, mode, query))
    xo = x[order]
    same = ((np.diff(query[order]) == 0) & (np.diff(mode[order]) == 0)
            & (np.abs(np.diff(xo)) <= 1e-9 * np.maximum(xo[1:], xo[:-1])))
    mode[order[1:][same]] += 1
    return (query, mode, x, slope, np.concatenate([conv, np.ones(w.size, dtype=bool)]),
            np.concatenate([res, np.zeros(w.size)]))


def _check_memory(r: float, w: np.ndarray) -> None:
    w_max = float(w.max())
    nb, cap = _branch_estimate(r, w_max)
    need = 16.0 * nb * cap + 64.0 * nb * w.size
    if not need <= MEMORY_LIMIT:
        raise ValueError(f"frequencies reach omega a/c_s = {w_max:.4g}: tracing {float(nb):.4g} branches at "
                         f"{w.size} frequencies needs about {need / 2**30:.3g} GiB, above the limit "
                         f"of {MEMORY_LIMIT / 2**30:.3g} GiB (pochhammer._tracer.MEMORY_LIMIT); "
                         "ask for lower frequencies (or fewer)")


def _with_series(r: float, w: np.ndarray, tiny: np.ndarray, options: dict) -> Roots:
    """Roots at w <= W_SERIES from the Rayleigh-Love series (L(0,1) only), the others
    from the tracer, merged in the order solve_roots returns them."""
    nu = poisson_ratio_of(r)
    c0 = math.sqrt(2.0 * (1.0 + nu))  # c_0 / c_s
    wt = w[tiny]
    x = wt / c0
    x = wt / (c0 * (1.0 - nu * nu * x * x / 4.0))  # one step: the correction is < 1e-120
    slope = c0 * (1.0 - 3.0 * nu * nu * x * x / 4.0)
    q = np.flatnonzero(tiny)
    n = q.size
    if tiny.all():
        return Roots(q, np.ones(n, dtype=np.int64), x, wt, slope, np.ones(n, dtype=bool),
                     np.zeros(n), np.zeros(1), np.full(n, "", dtype=object))
    rest = np.flatnonzero(~tiny)
    other = solve_roots(r, w[rest], **options)
    query = np.concatenate([rest[other.query], q])
    fields = [np.concatenate([getattr(other, f), v]) for f, v in (
        ("mode", np.ones(n, dtype=np.int64)), ("x", x), ("w", wt), ("slope", slope),
        ("converged", np.ones(n, dtype=bool)), ("residual", np.zeros(n)),
        ("reason", np.full(n, "", dtype=object)))]
    idx = np.lexsort((fields[1], query))
    mode, xx, ww, ss, cv, rs, rsn = (f[idx] for f in fields)
    return Roots(query[idx], mode, xx, ww, ss, cv, rs, other.cutoffs, rsn)


def solve_roots(r: float, w: np.ndarray, *, rtol: float = RTOL, precision: str = "double",
                dps: int = 30, strict: bool = True, progress: bool | None = False,
                maxiter: int = MAX_ITER) -> Roots:
    """Every L(0,n) root at the dimensionless frequencies ``w`` (>= 0).

    ``maxiter``: iteration cap of each root's Newton iteration (and of its mpmath polish);
    a root that does not meet ``rtol`` within it is flagged (``converged`` False) and,
    with ``strict``, raises :class:`TracerError`. ``progress``: draw a bar during the
    mpmath polish (True, or None for "on a terminal"); off by default, since a library
    call should not write to the terminal unasked.
    """
    maxiter = require_integer("maxiter", maxiter, minimum=1)
    rtol = require_positive("rtol", rtol)
    if not rtol < 1.0:
        raise ValueError(f"rtol={rtol!r} must be < 1")
    if precision not in ("double", "mpmath"):
        raise ValueError(f"precision={precision!r} must be 'double' or 'mpmath'")
    if precision == "mpmath":
        dps = require_integer("dps", dps, minimum=16)  # decimal digits for mpmath
    w = as_float_array("frequencies", w, minimum=0.0)
    if abs(poisson_ratio_of(r)) < NU_ZERO_TOL:
        r = 0.5
    _check_memory(r, w)
    tiny = (w > 0.0) & (w <= W_SERIES)
    if tiny.any():
        return _with_series(r, w, tiny, dict(rtol=rtol, precision=precision, dps=dps,
                                             strict=strict, progress=progress, maxiter=maxiter))
    order = np.argsort(w, kind="stable")
    ws = w[order]
    w_max = float(ws[-1]) if ws[-1] > 0 else 1.0
    br, tab = _trace(r, w_max, rtol=rtol)
    form = _form(r)
    qi, mode, x, slope, conv, res = K.solve_queries(ws, br.nodes_x, br.nodes_w, br.nodes_s,
                                                    br.node_start, r, form, tab, rtol,
                                                    NEWTON_TOL, int(maxiter))
    query = order[qi]
    if form == K.FORM_NU0:
        query, mode, x, slope, conv, res = _add_plane_wave(w, br, tab, query, mode, x, slope,
                                                           conv, res)
    wq = w[query]
    reason = np.where(conv, "", f"Newton did not meet rtol={rtol:g} in maxiter={maxiter}"
                      " iterations").astype(object)
    too_big = conv & ~(res <= max(BACKWARD_TOL, rtol))
    conv = conv & ~too_big
    for i in np.flatnonzero(too_big):
        reason[i] = (f"backward error {res[i]:.3g} exceeds max(BACKWARD_TOL, rtol) = "
                     f"{max(BACKWARD_TOL, rtol):.3g}: not a root")
    # A root held back by the double-precision noise of the determinant (its terms
    # cancel, e.g. L(0,1) for nu -> -1) is solved again in mpmath. It counts only if that
    # meets rtol close to where it started, on a curve of the same slope (a root of a
    # neighbouring branch would have another).
    for i in np.flatnonzero(~conv & (res <= RESCUE_BACKWARD) & (x > 0.0)):
        xi, si, ok, ri = _mp_polish(x[i], wq[i], r, RESCUE_DPS, int(maxiter), tol=1e-3 * rtol)
        if ok and ri <= max(BACKWARD_TOL, rtol) and abs(si - slope[i]) <= RESCUE_SLOPE_TOL:
            x[i], slope[i], conv[i], res[i], reason[i] = xi, si, True, ri, ""
    if precision == "mpmath":
        with Progress(x.size, f"mpmath polish ({dps} digits)", enabled=progress) as prog:
            for i in range(x.size):
                if x[i] > 0.0:  # a root at k = 0 is exact already (cutoff or omega = 0)
                    x0 = x[i]
                    x[i], slope[i], ok, res[i] = _mp_polish(x0, wq[i], r, int(dps), int(maxiter))
                    if conv[i] and not ok:
                        reason[i] = (f"the {dps}-digit polish did not converge within "
                                     f"MPMATH_MAX_SHIFT={MPMATH_MAX_SHIFT:g} of the double root")
                    conv[i] = conv[i] and ok
                prog.advance()
    if strict and not conv.all():
        i = int(np.flatnonzero(~conv)[0])
        raise TracerError(f"root of L(0,{mode[i] + 1}) did not converge at omega a/c_s = "
                          f"{wq[i]:.12g}, k a = {x[i]:.12g}: {reason[i]} (pass strict=False to "
                          "keep it flagged)")
    # one root per (query, branch interval) by construction; order by query, then k
    idx = np.lexsort((x, query))
    return Roots(query[idx], mode[idx] + 1, x[idx], wq[idx], slope[idx], conv[idx], res[idx],
                 br.cutoffs, reason[idx])
