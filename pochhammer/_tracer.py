"""Root tracer for L(0,n): cutoffs, branch continuation, root queries, mpmath polish.

All tolerances are named module-level defaults (dimensionless unless said otherwise).
"""

from __future__ import annotations

import functools
import math
import threading
from dataclasses import dataclass

import mpmath
import numpy as np
from scipy import special
from scipy.optimize import brentq

from . import _kernels as K
from ._f11_origin import Z_MAX, f11_det, f11_noise
from ._pipe_f11_origin import Z_MAX_PIPE, pipe_f11_det, pipe_f11_noise
from ._bessel_table import bessel_table
from ._continuation import _pre_value
from ._determinant import combine
from ._flexural import combine_flexural, cutoffs_flexural, mp_g_set
from ._pipe_flexural import (mp_pipe_f_determinant, pipe_f_cutoffs, pipe_f_noise_terms, pipe_f_table,
                             pipe_f_w_noise)
from ._pipe_longitudinal import mp_pipe_determinant, pipe_cutoffs, pipe_root_noise, pipe_table
from ._pipe_thin import THIN_WALL_ETA, thin_det, thin_root_noise, thin_table, thin_w_noise
from ._results import spell_label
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
#: Largest and smallest continuation step in x = k a. Where a branch bends, the predictor
#: test sets the step; MAX_STEP holds where it does not (86 % of the steps of L(0,n) to
#: omega a/c_s = 200 at 0.1 once each branch had its own steps, 39 % at 0.25) and bounds
#: how wide a feature could hide between two samples. 0.25 against the earlier 0.1, then
#: 0.5 against 0.25, each on 56 workloads (nu from -0.9 to 0.49; L(0,n), F(1,n), F(2,n),
#: F(5,n) of the rod to w 60-200, pipes of radius ratio 0.5-0.95): the same labels and
#: counts, all converged, k within 5e-12 (0.5: within 2.5e-13). At 0.5 W4 has 65 154
#: samples against 79 995; 1.0 saves nothing more (the predictor test sets the rest).
MAX_STEP = 0.5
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
#: The continuation's first sample storage per branch: TRACE_FIRST_STORAGE +
#: TRACE_STORAGE_PER_W * (INCLUDE_FACTOR w_max + 1) steps (the lock-step trace of a
#: solid rod's L(0,n) needed 272 of 672 at w_max = 20, 3799 of 4272 at 200, with MAX_STEP
#: 0.1); it doubles as needed (up to MEMORY_LIMIT), so this only sets how often it is
#: copied.
TRACE_FIRST_STORAGE = 256
TRACE_STORAGE_PER_W = 16
#: Trace each branch on its own steps, lowest first, with the lock-step gap test
#: against the branch below (pochhammer._continuation.trace_each), then against the
#: branch above at every sample (verify_each); False: lock-step only (every branch at the
#: smallest step any needs). A branch set that fails is traced again in lock-step, so
#: this changes the cost, never the guarantee.
TRACE_EACH = True
#: That test reads the neighbouring branch from its cubic Hermite interpolant, trusted
#: to within this (in w; the interpolant's error is below the step's predictor error,
#: PREDICTOR_TOL); closer calls are settled by solving the neighbour there.
VERIFY_MARGIN = 10 * PREDICTOR_TOL
#: At w = omega a / c_s below this only L(0,1) (or F(1,1)) exists and the products of
#: the determinant's terms (x^2 w^2 ~ w^4) would underflow; the root there is the
#: Euler-Bernoulli series for F(1,1) (_f11_low), and for L(0,1) the Rayleigh-Love
#: series x = w / (c_0/c_s (1 - nu^2 x^2 / 4)), whose O(x^4) remainder is below 1e-200
#: relative (the continuation is accurate to 1e-14 down to w = 1e-80).
W_SERIES = 1e-60
#: F(1,1) where x = k a is below this: the Euler-Bernoulli-Hutchinson series, exact to
#: double precision (its remainder is O(x^4) relative to w).
X_SERIES_FLEXURAL = 1e-5
#: A double-precision root that did not meet rtol but whose backward error is below
#: RESCUE_BACKWARD (so it is near a root, held back by rounding noise) is polished at
#: RESCUE_DPS digits in mpmath before it is flagged.
RESCUE_BACKWARD = 1e-6
RESCUE_DPS = 30
#: ... and whose slope dw/dx (= c_g/c_s) moves by at most this under the polish.
RESCUE_SLOPE_TOL = 1e-4

_STATUS_TEXT = {
    K.STATUS_CAPACITY: "its samples would need more than MEMORY_LIMIT",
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
    Computed once per r up to the next power of two of ``w_limit`` (a read-only array).
    """
    limit = 2.0 ** math.ceil(math.log2(max(float(w_limit), 8.0)))
    w = _cutoffs_longitudinal(float(r), limit)
    return w[w <= w_limit]


@functools.lru_cache(maxsize=128)
def _cutoffs_longitudinal(r: float, w_limit: float) -> np.ndarray:
    n = int(w_limit / math.pi) + 3
    fam_beta = special.jn_zeros(1, n)
    fam_beta = fam_beta[fam_beta <= w_limit]
    w = np.sort(np.concatenate([fam_beta, _cutoff_family_alpha(r, w_limit)]))
    w.flags.writeable = False
    return w


def _branch_estimate(r: float, w_max: float, order: int = 0, eta: float = 0.0) -> tuple:
    """(branches traced, initial samples per branch) for frequencies up to w_max: the
    cutoffs of both k = 0 families are about pi / 1 and pi / sqrt(r) apart in w (for
    F(m,n) the plane-strain factor holds two interlaced families, so one more pi). The
    sample count is a generous bound on the continuation's steps, for the up-front memory
    check (:func:`_check_memory`; the trace's own storage grows from less as needed)."""
    w_inc = INCLUDE_FACTOR * w_max + 1.0
    per_pi = (1.0 + math.sqrt(r) + (1.0 if order > 0 else 0.0)) / (1.0 - eta)  # a pipe: per wall
    return int(w_inc * per_pi / math.pi) + 3 + order // 2, 4096 + int(200 * w_inc)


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
    lock_step: bool = False  # traced in lock-step (TRACE_EACH off, or its test failed)


def _form(r: float, order: int = 0, eta: float = 0.0) -> int:
    """The kernel's determinant: F(m,n) for order m >= 1; for L(0,n), nu = 0 exactly
    (r = 1/2) has an exact plane-wave factor that crosses every branch; L(0,n) of a pipe
    (radius ratio ``eta`` > 0) its own, and F(m,n) of a pipe Gazis's 6x6 or the wall's
    transfer matrix (:func:`_thin_wall`)."""
    if eta > 0.0 and order > 0:
        return (K.FORM_PIPE_THIN if _thin_wall(r, order, eta) else K.FORM_PIPE_F) + order
    if eta > 0.0:
        return K.FORM_PIPE_L_NU0 if r == 0.5 else K.FORM_PIPE_L
    if order > 0:
        return K.FORM_FLEXURAL + order
    return K.FORM_NU0 if r == 0.5 else K.FORM_GENERAL


#: F(1,1): the double-precision determinant is trusted from the x = k a where its
#: sensitivity to rounding of its Bessel values, relative to |w D_w| at the root,
#: falls below this (measured at run time, :func:`_f11_start`).
F11_NOISE_TARGET = 1e-13
#: The same for a pipe, where it is the resolution bound of its 6x6 (pipe_f_w_noise, 50x
#: pessimistic on the median), which a thin wall hardly gets below (1e-9 at eta 0.95):
#: from there the double root serves the continuation (its Newton accepts a stall at
#: NOISE_STEP = 1e-8), and every final root whose bound exceeds rtol is solved again
#: (_polish_noisy_roots: near the origin on the 6x6 over w^4, else mpmath).
F11_NOISE_TARGET_PIPE = 1e-8
#: A node of F(1,1) is solved in double precision, on the determinant with its factor in
#: w divided out (_f11_origin_root_w), where that resolves it to this (relative in w);
#: the others in mpmath, to a thousandth of it.
F11_NODE_TOL = 1e-13
#: Nodes of F(1,1): this many, geometric from k a = 1e-4 to F11_X_MAX.
F11_NODES = 48
F11_X_MAX = 8.0
#: A pipe's F(1,1) costs about ten times as much per mpmath evaluation (a 6x6 and series
#: in place of a 3x3 and Bessel functions): about half the density of nodes, from k b =
#: 1e-3 to F11_X_MAX_PIPE (the Hermite interpolant between them is only the continuation's
#: guess; every root below x_d is solved apart, by _f11_low). The nodes stop at the fourth resolved
#: one in a row; the range reaches further than the rod's because an auxetic pipe's 6x6
#: resolves F(1,1) only from k b = 2.5 (nu = -0.9, eta = 0.8: 5e-9 at 2.8, 1e-11 at 6.8).
F11_NODES_PIPE = 26
F11_X_MIN_PIPE = 1e-3
F11_X_MAX_PIPE = 16.0


def _f11_noise(r: float, x: np.ndarray, w: np.ndarray, eta: float = 0.0,
               thin: bool | None = None) -> np.ndarray:
    """Relative change of the F(1,1) root in w that rounding its Bessel values by one
    unit (2.2e-16, eight fixed sign patterns) causes, at the roots (x, w); for a pipe
    (``eta`` > 0) the first-order bound of its 6x6 (pipe_f_w_noise), or with ``thin``
    (default: :func:`_thin_wall`) the transfer matrix's resolution (thin_w_noise)."""
    from ._flexural import g_set_numpy

    if _thin_wall(r, 1, eta) if thin is None else thin:
        return thin_w_noise(np.asarray(x, dtype=float), np.asarray(w, dtype=float), r,
                            thin_table(eta, 1))
    if eta > 0.0:
        return pipe_f_w_noise(np.asarray(x, dtype=float), np.asarray(w, dtype=float), r,
                              pipe_f_table(eta, 1, 4.0 * F11_X_MAX_PIPE))

    ga = g_set_numpy(r * w * w - x * x, 1)[:3]
    gb = g_set_numpy(w * w - x * x, 1)[:3]
    D, _, Dw = combine_flexural(x, w, r, 1.0, *ga, *gb)
    signs = np.random.default_rng(12345).choice([-1.0, 1.0], size=(8, 6))
    noise = np.zeros_like(x)
    for sg in signs:
        pa = [g * (1.0 + s_ * 2.2e-16) for g, s_ in zip(ga, sg[:3])]
        pb = [g * (1.0 + s_ * 2.2e-16) for g, s_ in zip(gb, sg[3:])]
        noise = np.maximum(noise, np.abs(combine_flexural(x, w, r, 1.0, *pa, *pb)[0] - D))
    return noise / np.abs(w * Dw)


def _mp_w(x: float, w0: float, r: float, dps: int, order: int, maxiter: int = MAX_ITER,
          eta: float = 0.0, tol: float = 1e-25, curvature: tuple | None = None):
    """Newton in w at fixed x at ``dps`` digits, until a step is below ``tol`` relative:
    (w, dw/dx, converged). dw/dx is that of the last iterate evaluated, within ``tol``
    of w (off by about tol relative, not worth another evaluation). ``curvature``:
    (kappa, slope rate) of :func:`newton_curvature` in w at w0; with it the first step
    alone is accepted by :func:`_mp_polish`'s rule (in w), and dw/dx is carried to the
    new w by the slope rate."""
    ctx = _mp_context(dps)
    xm, wm, rm = ctx.mpf(x), ctx.mpf(w0), ctx.mpf(r)
    tol = ctx.mpf(tol)
    for it in range(maxiter):
        D, Dx, Dw = mp_determinant(xm, wm, rm, ctx, order, eta)
        step = D / Dw
        wm -= step
        if abs(step) <= tol * abs(wm):
            return float(wm), float(-Dx / Dw), wm > 0
        if it == 0 and _one_step_enough(curvature, float(step), float(tol), float(wm)):
            return float(wm), float(-Dx / Dw) - curvature[1] * float(step), wm > 0
    return float(wm), math.nan, False


#: Digits lost per decade of k b towards the origin by a pipe's F(m,n) determinant on
#: F(1,1): its P and SH fields of both radial functions and the divided SV columns all
#: tend to one rigid motion, and D falls as about (k b)^12 (measured: 1e-48 at k b = 1e-4
#: from terms of order 1).
F11_PIPE_DIGITS_PER_DECADE = 12


def _f11_dps(x: float, eta: float) -> int:
    """mpmath digits for F(1,1) at x near the origin."""
    if eta == 0.0:
        return RESCUE_DPS + 20
    return RESCUE_DPS + 20 + int(math.ceil(F11_PIPE_DIGITS_PER_DECADE * max(0.0, -math.log10(x))))


def _f11_start(r: float, eta: float = 0.0):
    """F(1,1) from the origin to x_d, where the double determinant becomes trustworthy
    (its noise at the roots below F11_NOISE_TARGET): nodes (x, w, dw/dx) on a geometric
    grid up to F11_X_MAX (a pipe: F11_X_MAX_PIPE), the origin first, each solved in
    double precision on the determinant over its factor in w where that resolves it to
    F11_NODE_TOL, else in mpmath. A pipe (radius ratio ``eta``) bends with the radius of gyration
    sqrt(1 + eta^2) / 2 of its section. Raises TracerError if the determinant the
    trace uses does not resolve F(1,1) within that range."""
    # (a pipe whose 6x6 does not resolve F(1,1) is on the transfer matrix: _thin_wall)
    nodes = _f11_nodes(r, eta, _thin_wall(r, 1, eta))
    if nodes is None:
        nu = poisson_ratio_of(r)
        x_max = F11_X_MAX if eta == 0.0 else F11_X_MAX_PIPE
        raise TracerError(f"F(1,1) at nu = {nu:.6g}: the double-precision determinant is too noisy "
                          f"up to k a = {x_max:g}")
    return nodes


@functools.lru_cache(maxsize=64)
def _thin_wall(r: float, order: int, eta: float) -> bool:
    """Whether a pipe's F(order,n) is traced on the wall's transfer matrix (_pipe_thin)
    rather than Gazis's 6x6: from THIN_WALL_ETA up; and F(1,n) below it where the 6x6
    does not resolve F(1,1) near k = 0 within the mpmath start's range (auxetic pipes:
    nu = -0.9 at eta 0.85-0.95, nu = -0.7 at 0.93), since the transfer matrix resolves it
    from k b = 0.05 there. Its rounding grows with k (b - a), so such a pipe's roots at
    high frequency are polished in mpmath more often (slower, not worse)."""
    if not (eta > 0.0 and order > 0):
        return False
    if eta >= THIN_WALL_ETA:
        return True
    return order == 1 and _f11_nodes(r, eta, False) is None


@functools.lru_cache(maxsize=64)
def _f11_nodes(r: float, eta: float, thin: bool):
    """_f11_start's nodes on the 6x6 or (``thin``) the transfer matrix, or None if that
    determinant does not resolve F(1,1) within the range."""
    nu = poisson_ratio_of(r)
    c0 = math.sqrt(2.0 * (1.0 + nu)) * math.sqrt(1.0 + eta * eta)
    xs = (np.geomspace(1e-4, F11_X_MAX, F11_NODES) if eta == 0.0
          else np.geomspace(F11_X_MIN_PIPE, F11_X_MAX_PIPE, F11_NODES_PIPE))
    ws, ss = [], []
    target = F11_NOISE_TARGET if eta == 0.0 else F11_NOISE_TARGET_PIPE
    run = 0  # nodes in a row whose noise is below the target
    # each guess extrapolates the local power law w ~ x^p (p = 2 at the origin, where
    # Euler-Bernoulli is exact); the digits cover the noise near the origin
    w_guess, p = 0.5 * c0 * xs[0] ** 2, 2.0
    for j, xi in enumerate(xs):
        if j > 0:
            w_guess = ws[-1] * (xi / xs[j - 1]) ** p
        got = _f11_origin_root_w(r, float(xi), w_guess, F11_NODE_TOL, MAX_ITER, eta)
        if got is not None:
            (wi, si, _), ok = got, True
        else:
            wi, si, ok = _mp_w(float(xi), w_guess, r, _f11_dps(float(xi), eta), 1, eta=eta,
                               tol=1e-3 * F11_NODE_TOL)
        if not ok:
            raise TracerError(f"F(1,1) at nu = {nu:.6g}: its mpmath start did not converge at k a = {xi:.6g}")
        ws.append(wi)
        ss.append(si)
        p = xi * si / wi
        # the noise falls as about x^-3 but dips at isolated points: ask for 4 good in a
        # row, and stop there (the nodes beyond are not used)
        run = run + 1 if _f11_noise(r, np.array([xi]), np.array([wi]), eta, thin)[0] <= target else 0
        if run == 4:
            break
    if run < 4:
        return None
    keep = len(ws) - 3  # up to the first node of the run
    ws, ss = np.asarray(ws), np.asarray(ss)
    return (np.concatenate([[0.0], xs[:keep]]), np.concatenate([[0.0], ws[:keep]]),
            np.concatenate([[0.0], ss[:keep]]))


#: Cutoffs closer than this (relative) come from the two k = 0 factors meeting: both
#: branches would start at one point and Newton would send them to one root. They are
#: started instead at x = X_SPLIT, where they have split (linearly: a conical point,
#: w = w_c +- c x with c of order 1, e.g. 0.58 for L(0,2)/L(0,3) at nu = 0.2834), each
#: found by a fine scan of the determinant in w there.
COINCIDENT_TOL = 1e-9
X_SPLIT = 1e-3
#: Points of that scan over +-SPLIT_WINDOW x (1 + w_c) around the common cutoff (at most
#: half-way to the next cutoff).
SPLIT_POINTS = 20_001
SPLIT_WINDOW = 1e-2


def _split_start(r, form, w_start, slope_start, curv_start, pre, tab, eta=0.0):
    """(x_start, w, slope, curvature) for the kernel: x = 0 and the cutoffs as they are,
    unless two cutoffs coincide (COINCIDENT_TOL); then every branch's value at X_SPLIT."""
    gaps = np.diff(w_start)
    if not np.any(gaps <= COINCIDENT_TOL * np.maximum(1.0, w_start[1:])):
        return 0.0, w_start, slope_start, curv_start
    x = X_SPLIT
    kern = K.family(form)
    w, s = np.empty_like(w_start), np.empty_like(w_start)
    b = 0
    while b < w_start.size:
        e = b + 1
        while e < w_start.size and w_start[e] - w_start[e - 1] <= COINCIDENT_TOL * max(1.0, w_start[e]):
            e += 1
        if e - b == 1:
            if b == 0 and pre[0].size > 1:  # F(1,1): its nodes
                w[b], s[b] = _f11_start_value(r, x, eta)
            else:
                guess = w_start[b] + slope_start[b] * x + 0.5 * curv_start[b] * x * x
                w[b], ok, s[b], _ = kern.newton_w(x, guess, r, form, tab, NEWTON_TOL, MAX_ITER)
                if not ok:
                    raise TracerError(f"could not start branch {b + 1} at k a = {x:g}")
        else:  # a cluster starting at one cutoff: its roots in w at x, by a scan
            wc = w_start[b]
            half = SPLIT_WINDOW * (1.0 + wc)
            if b > 0:
                half = min(half, 0.5 * (wc - w_start[b - 1]))
            if e < w_start.size:
                half = min(half, 0.5 * (w_start[e] - wc))
            grid = wc + half * np.linspace(-1.0, 1.0, SPLIT_POINTS)
            d = np.array([kern.det3(x, v, r, form, tab)[0] for v in grid])
            idx = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
            if idx.size != e - b:
                raise TracerError(f"{e - b} branches start at omega a/c_s = {wc:.12g} (coincident "
                                  f"cutoffs of the two k = 0 factors); {idx.size} roots found near it "
                                  f"at k a = {x:g}: cannot separate them")
            for j, i in enumerate(idx):
                guess = grid[i] - d[i] * (grid[i + 1] - grid[i]) / (d[i + 1] - d[i])
                w[b + j], ok, s[b + j], _ = kern.newton_w(x, guess, r, form, tab, NEWTON_TOL, MAX_ITER)
                if not (ok and grid[i] <= w[b + j] <= grid[i + 1]):
                    raise TracerError(f"could not start the coincident branches at omega a/c_s = {wc:.12g}")
        b = e
    if np.any(np.diff(w) <= 0):
        raise TracerError("the branches started at k a = X_SPLIT are not ordered")
    return x, w, s, np.zeros_like(w)


def _f11_start_value(r: float, x: float, eta: float = 0.0) -> tuple:
    """(w, dw/dx) of F(1,1) at x <= x_d, the cubic Hermite interpolant of its nodes
    (the values the kernel's branch 0 takes there)."""
    px, pw, ps = _f11_start(r, eta)
    return _pre_value(float(x), px, pw, ps)


#: Why a thin pipe's F(m,n) can fail: appended to the tracer's error.
_WALL_TEXT = (" (a pipe of radius ratio {eta:g}: near k = 0 and at low frequency Gazis's 6x6 loses "
              "the digits the continuation needs, as the tractions at its two surfaces nearly "
              "cancel and its fields tend to one rigid motion; from radius ratio THIN_WALL_ETA = "
              f"{THIN_WALL_ETA:g} up (and for F(1,n) wherever this happens near k = 0) a pipe's "
              "F(m,n) is traced by the wall's transfer matrix, "
              "which does not lose them)")


def _table(r: float, eta: float, order: int, s_max: float) -> np.ndarray:
    """The kernel's table for the form of (r, eta, order), covering sqrt|c| <= s_max."""
    if _thin_wall(r, order, eta):
        return thin_table(eta, order)
    if eta > 0.0:
        return pipe_f_table(eta, order, s_max) if order > 0 else pipe_table(eta, s_max)
    return bessel_table(s_max, order)


def _trace(r: float, w_max: float, *, rtol: float, order: int = 0, eta: float = 0.0):
    nu = poisson_ratio_of(r)
    form = _form(r, order, eta)
    w_inc = INCLUDE_FACTOR * w_max + 1.0
    curv_start = None
    pre = (np.empty(0), np.empty(0), np.empty(0))
    if order == 1:
        pre = _f11_start(r, eta)
    if order > 0:
        cut = (pipe_f_cutoffs(r, eta, order, w_inc) if eta > 0.0 else cutoffs_flexural(r, order, w_inc))[0]
        w_start = np.concatenate([[0.0], cut]) if order == 1 else cut
        slope_start = np.zeros_like(w_start)  # D is even in x: every branch leaves k = 0 flat
        curv_start = np.zeros_like(w_start)
        if order == 1:
            # F(1,1) leaves the origin as Euler-Bernoulli bending, w = (c_0/c_s) r_g x^2,
            # radius of gyration r_g = sqrt(1 + eta^2) / 2 of the section
            curv_start[0] = math.sqrt(2.0 * (1.0 + nu)) * math.sqrt(1.0 + eta * eta)
    else:
        cut = pipe_cutoffs(r, eta, w_inc)[0] if eta > 0.0 else cutoffs_dimensionless(r, w_inc)
        w_start = np.concatenate([[0.0], cut])
        slope_start = np.zeros_like(w_start)
        slope_start[0] = math.sqrt(2.0 * (1.0 + nu))  # c_0/c_s: L(0,1) leaves the origin at c_0
        if form in K.NU0_FORMS:
            # the branch through the origin is the plane-wave line, handled in closed form
            w_start, slope_start = w_start[1:], slope_start[1:]
    if curv_start is None:
        curv_start = np.zeros_like(w_start)
    all_cut = np.concatenate([[0.0], cut]) if order <= 1 else cut
    if w_start.size == 0:  # nu = 0 below the first cutoff: only the plane-wave line
        empty = np.empty(0)
        return _Branches(r, w_max, empty, empty, empty, np.zeros(1, dtype=np.int64),
                         all_cut), _table(r, eta, order, 4.0)
    w_drop = w_max * (1.0 + 1e-12) + 1e-12
    # L(0,1) phase speed stays above ~0.8 c_R >= 0.7 c_s, so every branch has left
    # [0, w_drop] well before x_cap; reaching it is reported as a failure, not hidden.
    # F(1,1) is slower at low frequency (w ~ (c_0/c_s) x^2 / 2): room for 2.5 x that.
    x_cap = 2.0 * w_inc / 0.7 + 2.0
    if order > 0:
        x_cap += 2.5 * math.sqrt(2.0 * w_inc / math.sqrt(2.0 * (1.0 + nu)))
    if eta > 0.0:
        # a thin wall's L(0,1) above its ring frequency bends like a plate's A0 mode,
        # w ~ (c_plate/c_s) (1 - eta) x^2 / sqrt(12): room for 2.5 x that too
        c_plate = math.sqrt(2.0 / (1.0 - nu))  # c_0 / sqrt(1 - nu^2), over c_s
        x_cap += 2.5 * math.sqrt(math.sqrt(12.0) * w_inc / (c_plate * (1.0 - eta)))
    s_max = 1.5 * max(x_cap, w_inc) + 4.0
    tab = _table(r, eta, order, s_max)
    cap = TRACE_FIRST_STORAGE + int(TRACE_STORAGE_PER_W * w_inc)
    cap_max = max(cap, int(MEMORY_LIMIT / (16 * w_start.size)))
    x0, w0, s0, c0 = _split_start(r, form, w_start, slope_start, curv_start, pre, tab, eta)
    kern = K.family(form)
    samples = None
    if TRACE_EACH:
        # each branch on its own steps, then the lock-step acceptance test on every sample;
        # where anything fails, the lock-step trace decides (and reports)
        status, xs, W, S, dev, first = kern.trace_each(
            r, form, x0, w0, s0, c0, *pre, w_drop, 1e-3, MAX_STEP, MIN_STEP, PREDICTOR_TOL,
            GAP_FRACTION, VERIFY_MARGIN, NEWTON_TOL, MAX_ITER, cap * w_start.size,
            cap_max * w_start.size // 2, x_cap, tab)  # (32 bytes a sample: x, w, slope, move)
        if status == K.STATUS_OK and kern.verify_each(xs, W, S, dev, first, r, form, tab, GAP_FRACTION,
                                                     VERIFY_MARGIN, NEWTON_TOL, MAX_ITER) < 0:
            samples = [(xs[first[b]:first[b + 1]], W[first[b]:first[b + 1]], S[first[b]:first[b + 1]],
                        int(first[b + 1] - first[b])) for b in range(w_start.size)]
    lock_step = samples is None
    if lock_step:
        status, count, xs, W, S, end = kern.trace(
            r, form, x0, w0, s0, c0, *pre, w_drop, 1e-3, MAX_STEP, MIN_STEP, PREDICTOR_TOL,
            GAP_FRACTION, NEWTON_TOL, MAX_ITER, cap, cap_max, x_cap, tab)
        if status != K.STATUS_OK:
            x = xs[count - 1]
            act = W[count - 1][np.isfinite(W[count - 1])]
            wall = _WALL_TEXT.format(eta=eta) if K.gazis_pipe_f(form) else ""
            raise TracerError(f"tracing failed: {_STATUS_TEXT.get(status, status)} at x = k a = {x:.6g}"
                              f" (branch values w = omega a/c_s = {np.array2string(act, precision=6)}){wall}")
        samples = [(xs, W[:, b], S[:, b], int(end[b])) for b in range(w_start.size)]
    nx, nw, ns, starts = [], [], [], [0]
    for b, (bxs, bW, bS, count_b) in enumerate(samples):
        bx, bw, bs, ok = kern.branch_nodes(bxs, bW, bS, count_b, r, form, tab, rtol, NEWTON_TOL, MAX_ITER)
        if x0 > 0.0:  # traced from X_SPLIT: the cutoff itself is the first node
            bx = np.concatenate([[0.0], bx])
            bw = np.concatenate([[w_start[b]], bw])
            bs = np.concatenate([[slope_start[b]], bs])
        if not ok:
            raise TracerError(f"could not locate a zero-group-velocity point of traced branch {b + 1}"
                              f" (starting at omega a/c_s = {w_start[b]:.6g}) within k a <= {bx[-1]:.6g}")
        nx.append(bx)
        nw.append(bw)
        ns.append(bs)
        starts.append(starts[-1] + bx.size)
    return _Branches(r, w_max, np.concatenate(nx), np.concatenate(nw), np.concatenate(ns),
                     np.asarray(starts, dtype=np.int64), all_cut, lock_step), tab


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


def mp_determinant(x, w, r, ctx=None, order: int = 0, eta: float = 0.0):
    """(D, D_x, D_w) unscaled, in the mpmath context ``ctx`` (default: mpmath's own):
    L(0,n) for ``order`` 0, F(order,n) otherwise."""
    ctx = mpmath.mp if ctx is None else ctx
    if eta > 0.0 and order > 0:
        return mp_pipe_f_determinant(x, w, r, eta, order, ctx)
    if eta > 0.0:
        return mp_pipe_determinant(x, w, r, eta, ctx, r == 0.5)
    x, w, r = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r)
    if order > 0:
        return combine_flexural(x, w, r, order, *mp_g_set(ctx, r * w * w - x * x, order),
                                *mp_g_set(ctx, w * w - x * x, order))
    fa = mp_g_set(ctx, r * w * w - x * x, 0)  # (f0, f1, f2) = (g_0, g_1, g_2)
    fb = mp_g_set(ctx, w * w - x * x, 0)
    return combine(x, w, r, *fa, *fb)


_MP_LOCAL = threading.local()


def _mp_context(dps: int):
    """This thread's private mpmath context, at ``dps`` digits (made once per thread:
    making one costs more than a polish), so the precision of mpmath's global context,
    which other threads may be using, is never changed."""
    ctx = getattr(_MP_LOCAL, "ctx", None)
    if ctx is None:
        ctx = _MP_LOCAL.ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


#: Newton's first mpmath step from a double root is accepted alone when
#: ONE_STEP_SAFETY * kappa * step^2 <= tol |x| (kappa = |D_xx / (2 D_x)|, estimated in
#: double precision by :func:`newton_curvature`): the error left after a step from
#: x0 is kappa (x0 - x*)^2 to leading order, and |x0 - x*| is the step to leading order.
ONE_STEP_SAFETY = 1e3
#: ... estimated by central differences of the double D_x and dw/dx over
#: CURVATURE_STEP * x; only for roots the double determinant resolves to
#: ONE_STEP_NOISE (relative) or better, so that those differences are good to
#: ONE_STEP_NOISE / CURVATURE_STEP = 1e-5 relative.
CURVATURE_STEP = 1e-4
ONE_STEP_NOISE = 1e-9


def newton_curvature(x: float, w: float, r: float, form: int, tab, in_w: bool = False) -> tuple | None:
    """(|D_xx / (2 D_x)|, d(dw/dx)/dx) at the point (x, w) from central differences
    of the double-precision determinant's partials over ``CURVATURE_STEP * x`` (in
    units of 1/x); with ``in_w`` the same in w at fixed x, (|D_ww / (2 D_w)|,
    d(dw/dx)/dw) over ``CURVATURE_STEP * w``. None if a partial there is zero or not
    finite."""
    det = K.family(form).det3
    h = CURVATURE_STEP * (w if in_w else x)
    dx0, dw0 = det(x, w, r, form, tab)[1:]
    _, dxp, dwp = det(x, w + h, r, form, tab) if in_w else det(x + h, w, r, form, tab)
    _, dxm, dwm = det(x, w - h, r, form, tab) if in_w else det(x - h, w, r, form, tab)
    vals = (dx0, dw0, dxp, dwp, dxm, dwm)
    if not all(math.isfinite(v) and v != 0.0 for v in vals):
        return None
    kappa = (abs(dwp - dwm) / abs(dw0) if in_w else abs(dxp - dxm) / abs(dx0)) / (4.0 * h)
    return kappa, (-dxp / dwp + dxm / dwm) / (2.0 * h)


def _one_step_enough(curvature: tuple | None, step: float, tol: float, v: float) -> bool:
    """The one-step rule of :func:`_mp_polish` and :func:`_mp_w`: Newton's first step
    ``step`` to ``v`` alone is accepted when ONE_STEP_SAFETY * kappa * step^2 <= tol |v|,
    kappa from :func:`newton_curvature` (None: never)."""
    return curvature is not None and ONE_STEP_SAFETY * curvature[0] * step * step <= tol * abs(v)


def _mp_polish(x: float, w: float, r: float, dps: int, maxiter: int = MAX_ITER,
               tol: float | None = None, order: int = 0, max_shift: float = MPMATH_MAX_SHIFT,
               eta: float = 0.0, curvature: tuple | None = None):
    """Newton in x at fixed w at ``dps`` digits, until a step is below ``tol`` relative
    (default 10^(3 - dps)). Returns (x, dw/dx, converged, residual); a root that moved
    by more than ``max_shift`` (relative) from x, or to x <= 0, has not converged.
    Once converged, dw/dx and the residual are those of the last iterate evaluated
    (within ``tol`` of x; Newton's step from it makes x's own residual about its square,
    so the residual returned bounds it), which saves a third of a pipe's polish.
    ``curvature``: (kappa, slope rate) of :func:`newton_curvature` at x; with it, the
    first step alone is accepted when ONE_STEP_SAFETY * kappa * step^2 <= tol |x|
    (quadratic convergence from a start already near the root: half a pipe's polish),
    and dw/dx is carried from x to the new x by the slope rate (the residual returned
    is x's, which bounds the new x's).
    It works in this thread's private context (:func:`_mp_context`).
    """
    ctx = _mp_context(dps)
    xm, wm, rm = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r)
    tol = ctx.mpf(10) ** (-dps + 3) if tol is None else ctx.mpf(tol)
    ok = False
    slope_shift = 0.0
    for it in range(maxiter):
        D, Dx, Dw = mp_determinant(xm, wm, rm, ctx, order, eta)
        if Dx == 0:
            break
        step = D / Dx
        x_eval = xm
        xm -= step
        if abs(step) <= tol * abs(xm):
            ok = True
            break
        if it == 0 and _one_step_enough(curvature, float(step), float(tol), float(xm)):
            ok = True
            slope_shift = -curvature[1] * float(step)
            break
    if ok:
        den = abs(x_eval * Dx) + abs(wm * Dw)
    else:
        D, Dx, Dw = mp_determinant(xm, wm, rm, ctx, order, eta)
        den = abs(xm * Dx) + abs(wm * Dw)
    res = float(abs(D) / den) if den else 0.0
    moved = abs(float(xm) - x) > max_shift * max(abs(x), 1e-300) or not xm > 0
    return float(xm), float(-Dx / Dw) + slope_shift, ok and not moved, res


def _add_plane_wave(w, br, tab, query, mode, x, slope, conv, res, form):
    """nu = 0: add the exact line w = sqrt(2) x and number all roots by their rank at fixed k.

    Ranking at fixed k is the labelling the nu -> 0+ limit gives (there the crossings are
    avoided), so L(0,1) follows the line up to its first crossing and then tends to c_R.
    """
    sq2 = math.sqrt(2.0)
    # a traced root lies above the line (gets one more rank) where its phase speed < c_p
    mode = mode + (sq2 * x < w[query]).astype(np.int64)
    xl = w / sq2
    below = np.zeros(w.size, dtype=np.int64)
    newton_w = K.family(form).newton_w
    for b in range(br.node_start.size - 1):
        nx = br.nodes_x[br.node_start[b]:br.node_start[b + 1]]
        nw = br.nodes_w[br.node_start[b]:br.node_start[b + 1]]
        for i in np.flatnonzero(xl <= nx[-1]):  # beyond its last node a branch is above w_max
            guess = float(np.interp(xl[i], nx, nw))
            wb, ok, _, _ = newton_w(xl[i], guess, br.r, form, tab, NEWTON_TOL, MAX_ITER)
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


#: A root whose double-precision resolution (root_noise) is worse than rtol is polished
#: in mpmath with RESCUE_DPS + log10(noise / 1e-16) digits; it may move by at most
#: max(MPMATH_MAX_SHIFT, NOISY_SHIFT_FACTOR * noise) from the double root
#: (:func:`noisy_dps`, :func:`noisy_shift`).
NOISY_SHIFT_FACTOR = 100.0


#: Digits a root's mpmath polish adds to RESCUE_DPS where its resolution bound is not
#: finite (a partial of the double determinant rounded to zero there): all of double's.
NO_BOUND_EXTRA_DPS = 16


def noisy_dps(noise: float) -> int:
    """mpmath digits for a root the double determinant resolves only to ``noise``
    (RESCUE_DPS + NO_BOUND_EXTRA_DPS where the bound is not finite)."""
    if not math.isfinite(noise):
        return RESCUE_DPS + NO_BOUND_EXTRA_DPS
    return RESCUE_DPS + int(math.ceil(math.log10(max(noise, 1e-16) / 1e-16)))


def _polish_digits(lost: int, mp_dps: int, rtol: float) -> tuple:
    """(digits, tolerance) of the mpmath polish of a root whose double evaluation loses
    ``lost`` digits: RESCUE_DPS + lost, to a thousandth of rtol; with precision="mpmath"
    (``mp_dps`` > 0) at least mp_dps + lost, to that precision's tolerance."""
    return max(RESCUE_DPS, mp_dps) + lost, (10.0 ** (3 - mp_dps) if mp_dps else 1e-3 * rtol)


def noisy_shift(noise: float, floor: float = MPMATH_MAX_SHIFT) -> float:
    """Largest relative move of the polish of a root resolved only to ``noise``:
    max(floor, NOISY_SHIFT_FACTOR * noise), and ``floor`` alone where the bound is not
    finite (without one, a far move is as likely another branch's root as this one)."""
    return max(floor, NOISY_SHIFT_FACTOR * noise) if math.isfinite(noise) else floor


#: Weight (units of the double epsilon) of the A-and-B term of pipe_f_noise_terms, the
#: roots' change under one unit of rounding of A = r w^2 - x^2 and B = w^2 - x^2, in a
#: pipe's F(m,n) root-resolution bound (root_noise; the entries' own rounding, VALUE_ULPS of
#: _pipe_flexural, is the other term; L(0,n)'s is _pipe_longitudinal.PIPE_L_AB_ULPS).
#: Near a cutoff (k -> 0) both grow as 1 / k^2, and the errors there exceed what one
#: unit explains: the Bessel values near their zeros are good to their table's absolute
#: accuracy only, which the term stands for. Calibrated against the independent Gazis
#: oracle's roots just above the cutoffs (f / f_c - 1 = 1e-8 to 1e-2; 9 pipes, nu -0.95
#: to 0.49, eta 0.1 to 0.85, F(m,n) up to m = 8; 902 roots): every error is at most a
#: third of the bound (up to 43 times one unit of this term where the entries' term
#: does not cover them).
PIPE_F_AB_ULPS = 120.0
#: ... and the factor on a pipe's F(m,n) entries' term (pipe_f_root_noise, calibrated
#: away from cutoffs at VALUE_ULPS = 5): just above F(3,n)'s cutoffs (nu 0.3, eta 0.5)
#: the errors reach 3.6 of its units, where the A-and-B term is small.
PIPE_F_ENTRY_FACTOR = 2.0


def root_noise(x, w, r, form, tab):
    """Relative resolution in x at fixed w of the roots (x, w) (arrays) of a pipe or a
    solid rod (K.rod_root_noise)."""
    if K.rod_form(form):
        return K.rod_root_noise(np.asarray(x, dtype=float), np.asarray(w, dtype=float), r, form, tab)
    if form >= K.FORM_PIPE_THIN:  # (no Bessel values, nor A and B, to round)
        return thin_root_noise(x, w, r, tab)
    x, w = np.asarray(x, dtype=float), np.asarray(w, dtype=float)
    if form < K.FORM_PIPE_F:  # L(0,n): both terms from one evaluation (pipe_det_noise)
        return pipe_root_noise(x, w, r, tab, form == K.FORM_PIPE_L_NU0)
    values, ab = pipe_f_noise_terms(x, w, r, tab)
    return PIPE_F_ENTRY_FACTOR * values + PIPE_F_AB_ULPS * 2.220446049250313e-16 * ab


#: Newton steps of a transfer-matrix rescue (_thin_rescue) before it gives up.
THIN_RESCUE_ITER = 8


def _thin_rescue(r, eta, order, x, w, noise, rtol, in_w=False):
    """A pipe's F(order,n) root (x, w) that Gazis's 6x6 resolves only to ``noise``
    (relative), solved again by Newton in x at fixed w (``in_w``: in w at fixed x) on the
    wall's transfer matrix (_pipe_thin: the same modes, 15-170 us per evaluation against
    1-50 ms for the mpmath 6x6). Returns (the new x, or w, dw/dx, backward error) if it
    converges to rtol, stays within noisy_shift(noise) of where it started, the transfer
    matrix resolves it to rtol (thin_root_noise, thin_w_noise) and its backward error is
    at most max(BACKWARD_TOL, rtol); else None (the caller goes on to mpmath). Its
    rounding grows with k (b - a), so it serves the low-frequency roots of thick walls
    (F(1,1) near k = 0).
    The resolution is judged where the root starts (it moves by at most the shift
    allowed, over which the bound does not change), before any Newton step is spent."""
    tab = thin_table(eta, order)
    resolution = (thin_w_noise if in_w else thin_root_noise)(np.array([x]), np.array([w]), r, tab)[0]
    if not resolution <= rtol:
        return None
    v0 = w if in_w else x
    for _ in range(THIN_RESCUE_ITER):
        D, Dx, Dw = thin_det(x, w, r, tab)
        if Dx == 0.0 or Dw == 0.0 or not math.isfinite(D):
            return None
        if in_w:
            step = D / Dw
            w -= step
        else:
            step = D / Dx
            x -= step
        if abs(step) <= rtol * abs(w if in_w else x):  # its rounding (about 1e-13) stops it near there
            break
    else:
        return None
    v = w if in_w else x
    if not abs(v - v0) <= noisy_shift(noise) * abs(v0):
        return None
    D, Dx, Dw = thin_det(x, w, r, tab)
    res = float(K._backward_error(x, w, D, Dx, Dw))
    return (v, -Dx / Dw, res) if res <= max(BACKWARD_TOL, rtol) else None


#: Weight (units of the double epsilon) of the A-and-B term in the resolution bound of a
#: pipe's L(0,n) root whose Bessel values are mpmath's at the exact A and B, rounded to
#: double (_exact_values_root): those values carry no table error, only their own
#: rounding and that of A, B and x^2 - B in the double combine. Calibrated against the
#: independent Gazis oracle (pipe_oracle of the tests; 20 pipes, nu -0.95 to 0.49, eta
#: 0.1 to 0.85; 610 roots: those just above the first three cutoffs, f / f_c - 1 = 1e-8
#: to 1e-2, and those of a sweep to w = 40 whose table bound exceeds 2e-13): one unit
#: would be needed 1.18 times over for the bound to be 3x every error after the step;
#: with 2 the smallest ratio is 4.1 (median 31).
EXACT_VALUES_AB_ULPS = 2.0
#: ... and of the field whose values stay the table's, where only the other field's are
#: mpmath's (half the cost; _exact_values_root takes it where its bound allows): the
#: table's PIPE_L_AB_ULPS (30) covered both fields' table errors together; one field's
#: alone needed up to 33 (B's values exact, just above a cutoff of nu -0.5, eta 0.1) for
#: the bound to be 3x the error on the same 610 roots; with 45 the smallest ratio is 4.0.
EXACT_VALUES_TABLE_ULPS = 45.0
#: Evaluations an exact-values rescue (_exact_values_root) may spend before it gives up.
EXACT_VALUES_ITER = 3
#: ... and it is not tried where the same bound formed from the table's values (free: no
#: mpmath) exceeds this times rtol: next to a cutoff, where the double entries cancel,
#: it would be refused after its mpmath values were paid for (the bound's terms change
#: with the values only by the table's error, far less than this factor).
EXACT_VALUES_SCREEN = 2.0


def exact_values_det(x: float, w: float, r: float, eta: float, form: int, tab=None,
                     exact: tuple = (True, True), ab_ulps: float = EXACT_VALUES_AB_ULPS) -> tuple:
    """(D, D_x, D_w, bound) of a pipe's L(0,n) determinant at (x, w) from mpmath's Bessel
    values and their c-derivatives at the exact A and B (mp_pipe_values at RESCUE_DPS
    digits), rounded to double and combined in double precision; the bound as the
    table's (noise_of_values) with ``ab_ulps`` for its A-and-B term. ``exact``: which
    fields (A, B) take mpmath's values; the other takes the table's (``tab``), and its
    share of the A-and-B term the weight EXACT_VALUES_TABLE_ULPS."""
    from ._pipe_longitudinal import mp_pipe_values, noise_of_values, pipe_values

    mp = mp_pipe_values(x, w, r, eta, _mp_context(RESCUE_DPS), scaled=True, fields=exact)
    args, ulps = [], []
    for c, take, (mode, t, v) in zip((r * w * w - x * x, w * w - x * x), exact, (mp[:3], mp[3:])):
        if take:
            args += [mode, float(t), tuple(float(q) for q in v)]
        else:
            args += list(pipe_values(c, tab))
        ulps.append(float(ab_ulps) if take else EXACT_VALUES_TABLE_ULPS)
    if args[0] < 0 or args[3] < 0:  # (outside the table)
        return math.nan, math.nan, math.nan, math.inf
    return noise_of_values(x, w, r, float(eta), *args, form == K.FORM_PIPE_L_NU0, *ulps)


def _exact_values_root(r, eta, form, tab, x, w, noise, rtol, curvature):
    """A pipe's L(0,n) root (x, w) that its table resolves only to ``noise``, solved again
    by Newton in x at fixed w on exact_values_det (mpmath's Bessel values at the exact A
    and B, combined in double; of one field only where the other's table share of the
    bound leaves room): a half or a quarter of the cost of an mpmath polish. It
    serves roots that the table's absolute accuracy holds back (near a zero-group-velocity
    point, where D_x is small), not those next to a cutoff, where the double entries
    themselves cancel (their bound says so, and EXACT_VALUES_SCREEN skips them first).
    A step is accepted alone by the rule of _mp_polish (_one_step_enough, ``curvature``
    from newton_curvature) or once it is below the resolution; the root is returned as
    (x, dw/dx, backward error) if its bound (noise_of_values, each field's share of the
    A-and-B term weighted EXACT_VALUES_AB_ULPS where its values are mpmath's and
    EXACT_VALUES_TABLE_ULPS where they are the table's) meets rtol, it stays within
    noisy_shift(noise) of x and its backward error is at most max(BACKWARD_TOL, rtol);
    else None (the caller goes on to mpmath)."""
    from ._pipe_longitudinal import noise_of_values, pipe_values

    X, u = x * x, w * w
    (mA, tA, vA), (mB, tB, vB) = pipe_values(r * u - X, tab), pipe_values(u - X, tab)
    if mA < 0 or mB < 0:
        return None

    def predicted(a_ulps, b_ulps):  # the bound from the table's values: no mpmath
        return noise_of_values(x, w, r, float(eta), mA, tA, vA, mB, tB, vB, form == K.FORM_PIPE_L_NU0,
                               a_ulps, b_ulps)[3]

    # one field in mpmath (half the cost) where the other's table share leaves room;
    # both where only that meets rtol (or where one alone just missed it)
    e, t = EXACT_VALUES_AB_ULPS, EXACT_VALUES_TABLE_ULPS
    tries = [ex for ex, p in (((False, True), predicted(t, e)), ((True, False), predicted(e, t))) if p <= rtol][:1]
    if predicted(e, e) <= EXACT_VALUES_SCREEN * rtol:
        tries.append((True, True))
    for exact in tries:
        got = _exact_values_newton(r, eta, form, tab, x, w, noise, rtol, curvature, exact)
        if got is not None:
            return got
    return None


def _exact_values_newton(r, eta, form, tab, x, w, noise, rtol, curvature, exact):
    """The Newton iteration of :func:`_exact_values_root` on exact_values_det with the
    fields ``exact`` from mpmath."""
    x0 = x
    for _ in range(EXACT_VALUES_ITER):
        D, Dx, Dw, bound = exact_values_det(x, w, r, eta, form, tab, exact)
        if not (bound <= rtol and Dx != 0.0 and Dw != 0.0 and math.isfinite(D)):
            return None
        step = D / Dx
        x_eval, slope = x, -Dx / Dw
        x -= step
        if abs(step) <= bound * abs(x):
            break
        if _one_step_enough(curvature, step, 1e-3 * rtol, x):
            slope -= curvature[1] * step  # carried to the new x, as _mp_polish does
            break
    else:
        return None
    res = float(K._backward_error(x_eval, w, D, Dx, Dw))
    if abs(x - x0) <= noisy_shift(noise) * x0 and x > 0.0 and res <= max(BACKWARD_TOL, rtol):
        return x, slope, res
    return None


@functools.lru_cache(maxsize=128)
def _dilatational_zeros_p(r: float, w_limit: float) -> np.ndarray:
    """The zeros p = w sqrt(r) of 2 J1(p)/p - J0(p)/r up to w_limit (read-only)."""
    p = _cutoff_family_alpha(r, w_limit) * math.sqrt(r)
    p.flags.writeable = False
    return p


def _cutoff_local_root(r, eta, form, tab, x, w, noise, rtol, maxiter, order=0):
    """A solid rod's L(0,n) or F(order,n) root, or a pipe's L(0,n) root, (x, w) that its
    determinant as it stands resolves only to ``noise``, solved again on its k = 0 value
    plus X times its mean slope (_cutoff_local, _pipe_cutoff_local: in double precision,
    but for a F(m,n) root's k = 0 value, once in mpmath, and a pipe's factor next to its
    zero). Returns (x, dw/dx, backward error) if that converges, its own bound meets
    rtol, it stays within noisy_shift(noise) of x and its backward error is at most
    max(BACKWARD_TOL, rtol); else None (the caller goes on to mpmath)."""
    if form == K.FORM_PIPE_L:
        from ._pipe_cutoff_local import local_pipe_root

        xi, si, ri, bound, ok = local_pipe_root(r, eta, tab, x, w, rtol, maxiter)
    else:
        from ._cutoff_local import local_root

        limit = 2.0 ** math.ceil(math.log2(max(2.0 * w + 8.0, 8.0)))
        zeros = _dilatational_zeros_p(float(r), limit) if order == 0 else np.empty(0)
        xi, si, ri, bound, ok = local_root(r, tab, x, w, rtol, maxiter, zeros, order=order)
    if ok and bound <= rtol and abs(xi - x) <= noisy_shift(noise) * x and ri <= max(BACKWARD_TOL, rtol):
        return xi, si, ri
    return None


def _polish_noisy_roots(r, eta, form, tab, wq, x, slope, conv, res, reason, apart,
                        rtol, maxiter, order=0, mode=None, mp_dps=0, noise=None):
    """Roots the double determinant cannot resolve to rtol (root_noise): near a cutoff,
    where the condition number of k grows as 1 / k^2 (a solid rod's or a pipe's); in
    thin walls (and as nu -> -1), where the rows of a pipe's two surfaces nearly
    cancel. They are solved again, in place, by the first of these that resolves them:
    a F(1,1) root (``mode`` 0) near the origin (|A|, |B| <= Z_MAX, Z_MAX_PIPE) on the
    3x3 over w^2 or the 6x6 over w^4 (_f11_origin_root), which have no cancellation there
    (not a root near a cutoff: their resolution bounds are the origin's, blind to the
    cutoff's); a solid rod's root, or a pipe's L(0,n) root, on its k = 0 value plus X
    times its mean slope (_cutoff_local_root); a pipe's F(m,n) root of Gazis's 6x6 on the
    wall's transfer matrix (_thin_rescue); then mpmath. One that does not converge there
    is flagged with the reason. With ``mp_dps`` (precision="mpmath") every such
    root is polished in mpmath to that precision's tolerance instead (the caller's
    polish of every root skips these), with at least the digits its bound asks for.
    ``noise``: the roots' bounds where the root queries formed them already (NaN where
    not; None: none)."""
    if noise is None:
        noise = root_noise(x, wq, r, form, tab)
    else:
        todo = np.isnan(noise)
        if todo.any():
            noise = noise.copy()
            noise[todo] = root_noise(x[todo], wq[todo], r, form, tab)
    for i in np.flatnonzero((noise > rtol) & (x > 0.0) & ~apart):
        shift = noisy_shift(float(noise[i]))
        x0, w0, n0 = float(x[i]), float(wq[i]), float(noise[i])
        got = None  # the double-precision forms first, in the order of the docstring
        if order == 1 and (mode is None or mode[i] == 0) and not mp_dps:
            got = _f11_origin_root(r, w0, x0, rtol, maxiter, eta, shift)
        if got is None and (K.rod_form(form) and form != K.FORM_NU0 or form == K.FORM_PIPE_L) and not mp_dps:
            got = _cutoff_local_root(r, eta, form, tab, x0, w0, n0, rtol, maxiter, order)
        if got is None and K.gazis_pipe_f(form) and not mp_dps:
            got = _thin_rescue(r, eta, order, x0, w0, n0, rtol)
        # (the one-step rule's curvature, for the last two: in double precision, at x0)
        curv = newton_curvature(x0, w0, r, form, tab) if got is None and n0 <= ONE_STEP_NOISE else None
        if got is None and form in (K.FORM_PIPE_L, K.FORM_PIPE_L_NU0) and not mp_dps:
            got = _exact_values_root(r, eta, form, tab, x0, w0, n0, rtol, curv)
        if got is not None:
            apart[i] = True
            x[i], slope[i], res[i] = got
            conv[i], reason[i] = True, ""
            continue
        dps, tol = _polish_digits(noisy_dps(noise[i]) - RESCUE_DPS, mp_dps, rtol)
        xi, si, ok, ri = _mp_polish(x[i], wq[i], r, dps, maxiter, tol=tol, order=order,
                                    max_shift=shift, eta=eta, curvature=curv)
        apart[i] = True
        if ok and ri <= max(BACKWARD_TOL, rtol):
            x[i], slope[i], conv[i], res[i], reason[i] = xi, si, True, ri, ""
        else:
            conv[i] = False
            reason[i] = (f"the double-precision determinant resolves this root only to "
                         f"{noise[i]:.2g} (relative) and its {dps}-digit polish did not converge")


def _check_memory(r: float, w: np.ndarray, order: int = 0, eta: float = 0.0) -> None:
    w_max = float(w.max())
    nb, cap = _branch_estimate(r, w_max, order, eta)
    need = 16.0 * nb * cap + 64.0 * nb * w.size
    if not need <= MEMORY_LIMIT:
        raise ValueError(f"frequencies reach omega a/c_s = {w_max:.4g}: tracing {float(nb):.4g} branches at "
                         f"{w.size} frequencies needs about {need / 2**30:.3g} GiB, above the limit "
                         f"of {MEMORY_LIMIT / 2**30:.3g} GiB (pochhammer._tracer.MEMORY_LIMIT); "
                         "ask for lower frequencies (or fewer)")


def _with_low(r: float, w: np.ndarray, low: np.ndarray, x, slope, conv, res, reason,
              options: dict, order: int, eta: float = 0.0) -> Roots:
    """Merge the lowest branch's roots at the frequencies ``low`` (solved apart) with the
    tracer's roots at the others, in the order solve_roots returns them."""
    wt = w[low]
    q = np.flatnonzero(low)
    n = q.size
    if low.all():
        return Roots(q, np.ones(n, dtype=np.int64), x, wt, slope, conv, res, np.zeros(1), reason)
    rest = np.flatnonzero(~low)
    other = solve_roots(r, w[rest], order=order, eta=eta, **options)
    query = np.concatenate([rest[other.query], q])
    fields = [np.concatenate([getattr(other, f), v]) for f, v in (
        ("mode", np.ones(n, dtype=np.int64)), ("x", x), ("w", wt), ("slope", slope),
        ("converged", conv), ("residual", res), ("reason", reason))]
    idx = np.lexsort((fields[1], query))
    mode, xx, ww, ss, cv, rs, rsn = (f[idx] for f in fields)
    return Roots(query[idx], mode, xx, ww, ss, cv, rs, other.cutoffs, rsn)


def _with_series(r: float, w: np.ndarray, tiny: np.ndarray, options: dict, eta: float = 0.0) -> Roots:
    """Roots at w <= W_SERIES from the Rayleigh-Love series (L(0,1) only; for a pipe
    c / c_0 = 1 - nu^2 x^2 (1 + eta^2) / 4, Love), the others from the tracer."""
    nu = poisson_ratio_of(r)
    c0 = math.sqrt(2.0 * (1.0 + nu))  # c_0 / c_s
    g = nu * nu * (1.0 + eta * eta) / 4.0
    wt = w[tiny]
    x = wt / c0
    x = wt / (c0 * (1.0 - g * x * x))  # one step: the correction is < 1e-120
    slope = c0 * (1.0 - 3.0 * g * x * x)
    n = wt.size
    return _with_low(r, w, tiny, x, slope, np.ones(n, dtype=bool), np.zeros(n),
                     np.full(n, "", dtype=object), options, 0, eta)


def hutchinson_a2(nu: float) -> float:
    """Second-order coefficient of F(1,1) of a solid rod: w = w_EB (1 - a2 x^2 + O(x^4)),
    w_EB = (c_0/c_s) x^2 / 2, a2 = (1 + 2 (1 + nu) / kappa) / 8 with Hutchinson's shear
    coefficient kappa = 6 (1 + nu)^2 / (7 + 12 nu + 4 nu^2) (J. R. Hutchinson, J. Appl.
    Mech. 68 (2001) 87-92), which makes Timoshenko's beam exact to this order."""
    kappa = 6.0 * (1.0 + nu) ** 2 / (7.0 + 12.0 * nu + 4.0 * nu * nu)
    return (1.0 + 2.0 * (1.0 + nu) / kappa) / 8.0


def _f11_origin_root(r: float, wt: float, x0: float, rtol: float, maxiter: int, eta: float = 0.0,
                     max_shift: float = 0.2):
    """F(1,1) at w = wt near the origin from the determinant with its factor in w divided
    out: the solid rod's 3x3 over w^2 (:mod:`pochhammer._f11_origin`) or, for a pipe of
    radius ratio ``eta``, Gazis's 6x6 over w^4 (:mod:`pochhammer._pipe_f11_origin`), both
    free of the cancellation near the origin; by Newton's method in x from x0: (x, dw/dx,
    backward error), or None where that does not resolve the root to rtol (its rounding
    bound, f11_noise or pipe_f11_noise, above rtol), does not converge, or lands more
    than ``max_shift`` (relative) from x0."""
    got = _origin_newton(r, x0, wt, rtol, maxiter, eta, max_shift, False)
    return None if got is None else (got[0], got[2], got[3])


def _f11_origin_root_w(r: float, x: float, w0: float, rtol: float, maxiter: int, eta: float = 0.0,
                       max_shift: float = 0.2):
    """The same by Newton's method in w at fixed x from w0 (frequencies_at's view): (w,
    dw/dx, backward error) or None, the resolution bound taken relative to w."""
    got = _origin_newton(r, x, w0, rtol, maxiter, eta, max_shift, True)
    return None if got is None else (got[1], got[2], got[3])


def _origin_newton(r, x, w, rtol, maxiter, eta, max_shift, in_w):
    if eta > 0.0:
        det = lambda xx, ww: pipe_f11_det(xx, ww, r, eta)  # noqa: E731
        z_max = Z_MAX_PIPE
    else:
        det = lambda xx, ww: f11_det(xx, ww, r)  # noqa: E731
        z_max = Z_MAX
    if not max(abs(r * w * w - x * x), abs(w * w - x * x)) <= z_max:  # e.g. a root near a cutoff
        return None
    v0 = w if in_w else x
    conv = False
    for _ in range(maxiter):
        D, Dx, Dw = det(x, w)
        d = Dw if in_w else Dx
        if d == 0.0 or not math.isfinite(D):
            return None
        step = D / d
        if in_w:
            w -= step
        else:
            x -= step
        if abs(step) <= rtol * abs(w if in_w else x):
            conv = True
            break
    v = w if in_w else x
    if not (conv and v > 0.0 and abs(v - v0) <= max_shift * v0):
        return None
    X, u = x * x, w * w
    if not max(abs(r * u - X), abs(u - X)) <= z_max:
        return None
    if eta > 0.0:
        noise = pipe_f11_noise(x, w, r, eta, in_w)
    else:  # relative in w; in x half that (w ~ x^2 near the origin) or less
        noise = f11_noise(x, w, r)
    if not noise <= rtol:
        return None
    D, Dx, Dw = det(x, w)
    den = abs(x * Dx) + abs(w * Dw)
    res = abs(D) / den if den > 0.0 else math.inf
    if not (Dw != 0.0 and res <= max(BACKWARD_TOL, rtol)):
        return None
    return x, w, -Dx / Dw, res


def _f11_low(r: float, wt: np.ndarray, options: dict, guess: np.ndarray | None = None,
             eta: float = 0.0):
    """F(1,1) at the frequencies ``wt`` below the x where the double-precision
    determinant is trusted (:func:`_f11_start`): towards the origin it loses about
    3-4 log10(1/x) digits more than elsewhere, since its P and SV fields become dependent
    as omega -> 0 and w ~ x^2 is far smaller than x there. Where x <= X_SERIES_FLEXURAL
    the Euler-Bernoulli series with Hutchinson's second order (solid rod); elsewhere in
    double precision, the solid rod's 3x3 over w^2 or a pipe's 6x6 over w^4, without that
    cancellation, where it resolves the root to rtol (:func:`_f11_origin_root`: down to
    k a ~ 0.03, a pipe of radius ratio 0.5 to k b ~ 0.1, at rtol 1e-12); the rest
    by Newton in mpmath from ``guess`` (the double-precision root, if given and positive:
    near x_d it is good to ~1e-13, so one or two steps do) or from the nodes of the
    branch, with enough digits for the cancellation. Returns (x, dw/dx, converged,
    residual, reason)."""
    nu = poisson_ratio_of(r)
    c0 = math.sqrt(2.0 * (1.0 + nu))
    a2 = hutchinson_a2(nu)
    px, pw, _ = _f11_start(r, eta)
    n = wt.size
    x = np.sqrt(2.0 * wt / c0)
    # Hutchinson's coefficient is the solid rod's: a pipe's F(1,1) is solved as below
    series = (x <= X_SERIES_FLEXURAL) & (eta == 0.0)
    for _ in range(2):
        x = np.where(series, np.sqrt(2.0 * wt / (c0 * (1.0 - a2 * np.minimum(x * x, 1e-10)))), x)
    slope = c0 * x * (1.0 - 2.0 * a2 * x * x)
    conv = np.ones(n, dtype=bool)
    res = np.zeros(n)
    reason = np.full(n, "", dtype=object)
    rtol, maxiter = options["rtol"], options["maxiter"]
    mp_dps = options["dps"] if options["precision"] == "mpmath" else 0
    for i in np.flatnonzero(~series):
        x0 = float(np.interp(math.sqrt(wt[i]), np.sqrt(pw), px))  # x ~ sqrt(w) near 0
        if guess is not None and np.isfinite(guess[i]) and abs(guess[i] - x0) < 0.1 * x0:
            x0 = float(guess[i])
        if not mp_dps:
            got = _f11_origin_root(r, float(wt[i]), x0, rtol, int(maxiter), eta)
            if got is not None:
                x[i], slope[i], res[i] = got
                continue
        noise = float(_f11_noise(r, np.array([x0]), wt[i:i + 1], eta)[0])
        # the digits the cancellation costs, on top of RESCUE_DPS (or of mp_dps)
        if math.isfinite(noise):
            lost = int(max(0.0, math.log10(noise / 1e-16))) + 5
        else:  # its D_w rounded to zero there: no estimate, so the origin's rule alone
            lost = _f11_dps(x0, eta) - RESCUE_DPS
        if eta > 0.0:
            lost = max(lost, _f11_dps(x0, eta) - RESCUE_DPS)
        dps, tol = _polish_digits(lost, mp_dps, rtol)
        xi, si, ok, ri = _mp_polish(x0, float(wt[i]), r, dps, int(maxiter), tol=tol, order=1,
                                    max_shift=0.2, eta=eta)
        ok = ok and ri <= max(BACKWARD_TOL, rtol)
        x[i], slope[i], conv[i], res[i] = xi, si, ok, ri
        if not ok:
            reason[i] = f"the {dps}-digit Newton iteration of F(1,1) did not converge"
    return x, slope, conv, res, reason


def solve_roots(r: float, w: np.ndarray, *, rtol: float = RTOL, precision: str = "double",
                dps: int = 30, strict: bool = True, progress: bool | None = False,
                maxiter: int = MAX_ITER, order: int = 0, torsional: bool = False,
                eta: float = 0.0) -> Roots:
    """Every L(0,n) root (``order`` 0) or F(order,n) root (``order`` >= 1) of the solid
    rod at the dimensionless frequencies ``w`` (>= 0); with ``torsional``, the exact
    T(0,n) roots instead (:mod:`pochhammer._torsional`), of a pipe of radius ratio
    ``eta`` if it is not 0.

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
    order = require_integer("order", order, minimum=0)
    if torsional:
        from ._torsional import torsional_roots
        return torsional_roots(w, precision=precision, dps=dps, eta=eta)
    if order == 0 and abs(poisson_ratio_of(r)) < NU_ZERO_TOL:
        r = 0.5
    _check_memory(r, w, order, eta)
    tiny = (w > 0.0) & (w <= W_SERIES) & (order <= 1)
    if tiny.any():
        options = dict(rtol=rtol, precision=precision, dps=dps, strict=strict,
                       progress=progress, maxiter=maxiter)
        if order == 0:
            return _with_series(r, w, tiny, options, eta)
        return _with_low(r, w, tiny, *_f11_low(r, w[tiny], options, eta=eta), options, 1, eta)
    srt = np.argsort(w, kind="stable")
    ws = w[srt]
    w_max = float(ws[-1]) if ws[-1] > 0 else 1.0
    br, tab = _trace(r, w_max, rtol=rtol, order=order, eta=eta)
    form = _form(r, order, eta)
    # F(1,1)'s nodes below the end of its start (_f11_start) interpolate those (not roots)
    x_exact0 = float(_f11_start(r, eta)[0][-1]) if order == 1 else 0.0
    qi, mode, x, slope, conv, res, noise = K.family(form).solve_queries(
        ws, br.nodes_x, br.nodes_w, br.nodes_s, br.node_start, r, form, tab, rtol, NEWTON_TOL,
        int(maxiter), x_exact0)
    query = srt[qi]
    reason = np.full(x.size, "", dtype=object)
    reason[~conv] = f"Newton did not meet rtol={rtol:g} in maxiter={maxiter} iterations"
    apart = np.zeros(x.size, dtype=bool)  # solved apart already: no rescue or polish
    if order == 1:  # F(1,1) near the origin is solved apart, below
        apart[(mode == 0) & (w[query] < _f11_start(r, eta)[1][-1])] = True
    _polish_noisy_roots(r, eta, form, tab, w[query], x, slope, conv, res, reason, apart, rtol,
                        int(maxiter), order, mode, int(dps) if precision == "mpmath" else 0, noise)
    if form in K.NU0_FORMS:
        n0 = x.size
        query, mode, x, slope, conv, res = _add_plane_wave(w, br, tab, query, mode, x, slope,
                                                           conv, res, form)
        extra = x.size - n0
        reason = np.concatenate([reason, np.full(extra, "", dtype=object)])
        apart = np.concatenate([apart, np.ones(extra, dtype=bool)])  # exact: w = sqrt(2) x
    wq = w[query]
    if order == 1:  # F(1,1) where the double determinant is too noisy: solved apart
        low = np.flatnonzero((mode == 0) & (wq < _f11_start(r, eta)[1][-1]) & (wq > 0.0))
        apart[low] = True
        (x[low], slope[low], conv[low], res[low],
         reason[low]) = _f11_low(r, wq[low], dict(rtol=rtol, precision=precision, dps=dps,
                                                   maxiter=maxiter), guess=x[low], eta=eta)
    too_big = conv & ~(res <= max(BACKWARD_TOL, rtol))
    conv = conv & ~too_big
    for i in np.flatnonzero(too_big):
        reason[i] = (f"backward error {res[i]:.3g} exceeds max(BACKWARD_TOL, rtol) = "
                     f"{max(BACKWARD_TOL, rtol):.3g}: not a root")
    # A root held back by the double-precision noise of the determinant (its terms
    # cancel, e.g. L(0,1) for nu -> -1) is solved again in mpmath. It counts only if that
    # meets rtol close to where it started, on a curve of the same slope (a root of a
    # neighbouring branch would have another).
    for i in np.flatnonzero(~conv & (res <= RESCUE_BACKWARD) & (x > 0.0) & ~apart):
        xi, si, ok, ri = _mp_polish(x[i], wq[i], r, RESCUE_DPS, int(maxiter), tol=1e-3 * rtol,
                                    order=order, eta=eta)
        if ok and ri <= max(BACKWARD_TOL, rtol) and abs(si - slope[i]) <= RESCUE_SLOPE_TOL:
            x[i], slope[i], conv[i], res[i], reason[i] = xi, si, True, ri, ""
    if precision == "mpmath":
        with Progress(x.size, f"mpmath polish ({dps} digits)", enabled=progress) as prog:
            for i in range(x.size):
                if x[i] > 0.0 and not apart[i]:  # a root at k = 0 is exact already
                    x0 = x[i]
                    x[i], slope[i], ok, res[i] = _mp_polish(x0, wq[i], r, int(dps), int(maxiter),
                                                            order=order, eta=eta)
                    if conv[i] and not ok:
                        reason[i] = (f"the {dps}-digit polish did not converge within "
                                     f"MPMATH_MAX_SHIFT={MPMATH_MAX_SHIFT:g} of the double root")
                    conv[i] = conv[i] and ok
                prog.advance()
    if strict and not conv.all():
        i = int(np.flatnonzero(~conv)[0])
        name = spell_label("flexural" if order else "longitudinal", order, mode[i] + 1)
        raise TracerError(f"root of {name} did not converge at omega a/c_s = "
                          f"{wq[i]:.12g}, k a = {x[i]:.12g}: {reason[i]} (pass strict=False to "
                          "keep it flagged)")
    # one root per (query, branch interval) by construction; order by query, then k
    idx = K.order_by_query(query, x, w.size)
    return Roots(query[idx], mode[idx] + 1, x[idx], wq[idx], slope[idx], conv[idx], res[idx],
                 br.cutoffs, reason[idx])
