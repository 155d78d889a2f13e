"""The tracer's continuation and root queries, written once for every determinant.

Everything here works in the dimensionless variables ``x = k a`` and
``w = omega a / c_s`` with the material number ``r = (c_s/c_p)^2``. Kernels never
raise: they return a status code that :mod:`pochhammer._tracer` turns into an error.

The branch picture the algorithm rests on: for fixed real k the frequencies of one
family are the eigenvalues of a self-adjoint problem of one symmetry class, so for k > 0
they are simple and ordered, ``w_1(x) < w_2(x) < ...`` (branches avoid each other, they
do not cross), and every branch starts at x = 0 at a cutoff of the k = 0 factorisation.
Each branch is therefore a smooth single-valued function ``w_n(x)``; it is traced by
continuation in x, where Newton's method in w is well conditioned even at
zero-group-velocity points (there only dw/dx vanishes, not dD/dw).

The functions that evaluate the determinant call ``det3(x, w, r, form, tab)`` -> (D, D_x,
D_w), a global that is not defined here (nor ``det3n``, the same with the root's
resolution bound, for the root queries): :mod:`pochhammer._kernels` compiles a copy of
them per family of determinants with ``det3`` bound to that family's (:data:`GENERIC`
names them). The helpers that do not evaluate it are compiled once, here.
"""

from __future__ import annotations

import math

import numba
import numpy as np

STATUS_OK = 0
STATUS_CAPACITY = 1       # more continuation steps were needed than storage allowed
STATUS_STEP_UNDERFLOW = 2  # the step fell below h_min: two roots could not be told apart
STATUS_RUNAWAY = 3        # a branch never left the frequency window

#: The functions compiled per family (each evaluates det3, or calls one that does).
GENERIC = ("newton_w", "trace", "_gap_ok", "trace_each", "verify_each", "_branch_w", "_extremum", "branch_nodes",
           "_solve_on_interval", "solve_queries", "values_at_x")


def det3(x, w, r, form, tab):
    """Placeholder for the family's determinant (D, D_x, D_w): each compiled copy of the
    :data:`GENERIC` functions has its own (:func:`pochhammer._kernels.family`)."""
    raise NotImplementedError("the continuation runs through pochhammer._kernels.family(form)")


def det3n(x, w, r, form, tab):
    """Placeholder for the family's (D, D_x, D_w, bound): det3's values and the root's
    resolution bound at (x, w) from the same evaluation (NaN where the family forms it
    apart)."""
    raise NotImplementedError("the continuation runs through pochhammer._kernels.family(form)")


#: newton_w: when the steps stall at the determinant's rounding noise (strong
#: cancellation between its terms, as for L(0,1) at nu -> -1) without meeting ``tol``,
#: the best iterate is still accepted if its step is below this (relative), after at
#: least NOISE_MIN_ITER iterations (so a stall, not a short iteration cap). The
#: continuation uses such values only as nodes; every returned root is checked again.
NOISE_STEP = 1e-8
NOISE_MIN_ITER = 8

#: Root queries: the seed of Newton's method in x is the root of the branch's cubic
#: Hermite interpolant, iterated until Newton's step there is below this fraction of the
#: node interval. The iteration converges quadratically, so the seed is then exact to
#: about its square, far below the interpolant's own error (~PREDICTOR_TOL): solving the
#: cubic more finely would only cost time.
SEED_TOL = 1e-7
#: Root queries: how far (as a fraction of the node interval) a root found by Newton's
#: method in x may lie outside the interval and still count as the interval's.
X_SLACK = 1e-9


#: newton_w's early stop (``early``, the continuation's samples): the iteration stops one
#: evaluation early where its convergence is plainly quadratic: after a step s_k below
#: EARLY_STEP (relative), if the next step it predicts, s_k^3 / s_(k-1)^2, is below
#: EARLY_MARGIN times the tolerance. The sample's w is then as good as before, but its
#: slope comes from the iterate before that last step: off by that step times
#: d(dw/dx)/dw there (up to 1e-8 relative at W4, where the slope is small or a neighbour
#: close). The slopes only seed the root queries' Newton iterations and the next step's
#: predictor, and every returned root is evaluated again. At W4 (counted, MAX_STEP 0.5):
#: the same samples, 2.65 -> 2.17 determinant evaluations a sample.
EARLY_STEP = 1e-11
EARLY_MARGIN = 1e-2


def newton_w(x, w0, r, form, tab, tol, maxit, early=False):
    """Root in w at fixed x from w0. Returns (w, converged, dw/dx, backward error: with
    ``early``, the early stop's predicted next step where it stopped so)."""
    w = w0
    best_w, best_step, best_s = w0, math.inf, math.nan
    prev = math.inf
    for _ in range(maxit):
        D, Dx, Dw = det3(x, w, r, form, tab)
        if Dw == 0.0 or not math.isfinite(D) or not math.isfinite(Dw):
            return w, False, math.nan, math.nan
        step = D / Dw
        a = abs(step)
        if a < best_step:
            best_w, best_step, best_s = w, a, -Dx / Dw
        w -= step
        scale = max(1.0, abs(w))
        if a <= tol * scale:
            return w, True, -Dx / Dw, a / max(abs(w), 1e-300)
        if early and prev < math.inf and a <= EARLY_STEP * scale and a * a * a <= EARLY_MARGIN * tol * scale * prev * prev:
            return w, True, -Dx / Dw, a * a * a / (prev * prev) / max(abs(w), 1e-300)
        prev = a
    if maxit >= NOISE_MIN_ITER and best_step <= NOISE_STEP * max(1.0, abs(best_w)):
        return best_w, True, best_s, best_step / max(abs(best_w), 1e-300)
    return w, False, math.nan, math.nan


@numba.njit(cache=True)
def _hermite(x, x0, x1, w0, w1, s0, s1):
    """Cubic Hermite interpolant on [x0, x1] and its derivative at x."""
    h = x1 - x0
    t = (x - x0) / h
    t2 = t * t
    t3 = t2 * t
    h00 = 2 * t3 - 3 * t2 + 1
    h10 = t3 - 2 * t2 + t
    h01 = -2 * t3 + 3 * t2
    h11 = t3 - t2
    val = h00 * w0 + h10 * h * s0 + h01 * w1 + h11 * h * s1
    d = ((6 * t2 - 6 * t) * w0 + (3 * t2 - 4 * t + 1) * h * s0
         + (-6 * t2 + 6 * t) * w1 + (3 * t2 - 2 * t) * h * s1) / h
    return val, d


@numba.njit(cache=True)
def _step_factor(ok, err):
    """The continuation's step control: the factor for the next step after a step whose
    Newton converged (``ok``) with predictor error ``err`` (in units of pred_tol; the error
    grows as h^3). A rejected step (not ok, or err > 1) is cut: by half if not ok, else
    towards err = 0.9^-3; an accepted one grows by up to 2."""
    if not ok:
        return 0.5
    if err > 1.0:
        return max(0.2, 0.9 * err ** (-1.0 / 3.0))
    return 2.0 if err < 1e-3 else min(2.0, 0.9 * err ** (-1.0 / 3.0))


@numba.njit(cache=True)
def _grown(xs, W, S, rows):
    """The sample storage with twice the rows, the first ``rows`` copied."""
    cap = 2 * xs.shape[0]
    xs2 = np.empty(cap)
    W2 = np.empty((cap, W.shape[1]))
    S2 = np.empty((cap, W.shape[1]))
    xs2[:rows] = xs[:rows]
    W2[:rows] = W[:rows]
    S2[:rows] = S[:rows]
    return xs2, W2, S2


@numba.njit(cache=True)
def _pre_value(x, pre_x, pre_w, pre_s):
    """Branch 0's value and slope at x <= pre_x[-1] from its given nodes (cubic Hermite):
    F(1,1) near the origin, from its nodes solved apart (_tracer._f11_start)."""
    lo, hi = 0, pre_x.shape[0] - 1  # bisection for the interval (np.searchsorted cost
    while hi - lo > 1:              # 0.7 s of compiling)
        mid = (lo + hi) // 2
        if pre_x[mid] < x:
            lo = mid
        else:
            hi = mid
    i = lo
    return _hermite(x, pre_x[i], pre_x[i + 1], pre_w[i], pre_w[i + 1], pre_s[i], pre_s[i + 1])


def trace(r, form, x_start, w_start, slope_start, curv_start, pre_x, pre_w, pre_s, w_drop, h_init,
          h_max, h_min, pred_tol, gap_frac, newton_tol, maxit, cap, cap_max, x_cap, tab):
    """Trace all branches together (lock-step in x) from their values at ``x_start``
    (0: their cutoffs).

    A step is accepted only when, for every active branch, Newton converged, the
    corrector moved less than ``pred_tol`` from the (quadratic) predictor and less than
    ``gap_frac`` of the distance to the neighbouring branches, and the branches stayed
    strictly ordered. Otherwise the step is cut. A branch leaves the active set once it
    and the branch below it are above ``w_drop`` and rising (branches above it are then
    above it too); the lowest such branch stays as a guard for the one below.

    Up to ``x = pre_x[-1]`` branch 0 is not solved but interpolated (cubic Hermite) from
    the given nodes ``(pre_x, pre_w, pre_s)`` (empty: not used): F(1,1) near the origin,
    where the double-precision determinant is too noisy, comes from nodes solved apart.

    Storage starts at ``cap`` samples and doubles when full, up to ``cap_max``.

    Returns (status, count, xs, W, S, end): samples ``xs[:count]``; for branch b the
    values ``W[:end[b], b]`` and slopes ``S[:end[b], b]`` (dw/dx), NaN in the rows
    ``end[b]:count``.
    """
    nb = w_start.shape[0]
    xs = np.empty(cap)
    W = np.empty((cap, nb))
    S = np.empty((cap, nb))
    end = np.zeros(nb, dtype=np.int64)
    curv = curv_start.copy()  # d2w/dx2 of the predictor (nonzero only for F(1,1) at the origin)
    wpred = np.empty(nb)
    wnew = np.empty(nb)
    snew = np.empty(nb)
    xs[0] = x_start
    for b in range(nb):
        W[0, b] = w_start[b]
        S[0, b] = slope_start[b]
    nact = nb
    j = 0
    x = x_start
    h = h_init
    status = STATUS_OK
    while nact > 0:
        if j + 1 >= xs.shape[0]:
            if 2 * xs.shape[0] > cap_max:
                status = STATUS_CAPACITY
                break
            xs, W, S = _grown(xs, W, S, j + 1)
        if x > x_cap:
            status = STATUS_RUNAWAY
            break
        xn = x + h
        ok = True
        err = 0.0
        for b in range(nact):
            wp = W[j, b] + S[j, b] * h + 0.5 * curv[b] * h * h
            wpred[b] = wp
            if b == 0 and pre_x.shape[0] > 1 and xn <= pre_x[-1]:
                wn, sn = _pre_value(xn, pre_x, pre_w, pre_s)
                conv = True
            else:
                wn, conv, sn, _ = newton_w(xn, wp, r, form, tab, newton_tol, maxit)
            if not conv:
                ok = False
                break
            wnew[b] = wn
            snew[b] = sn
            err = max(err, abs(wn - wp) / pred_tol)
        if ok:
            for b in range(nact):
                gap = math.inf
                if b > 0:
                    gap = min(gap, wnew[b] - wnew[b - 1])
                if b < nact - 1:
                    gap = min(gap, wnew[b + 1] - wnew[b])
                # every branch has w > 0 for k > 0; D is even in w, so Newton can land on
                # the mirror -w of a root (F(1,1) near the origin)
                if gap <= 0.0 or wnew[b] <= 0.0 or abs(wnew[b] - wpred[b]) > gap_frac * gap:
                    ok = False
                    break
        if not ok or err > 1.0:
            h *= _step_factor(ok, err)
            if h < h_min:
                status = STATUS_STEP_UNDERFLOW
                break
            continue
        j += 1
        xs[j] = xn
        for b in range(nact):
            curv[b] = (snew[b] - S[j - 1, b]) / h
            W[j, b] = wnew[b]
            S[j, b] = snew[b]
        for b in range(nact, nb):
            W[j, b] = math.nan
            S[j, b] = math.nan
        x = xn
        # Drop rising branches above w_drop from the top, but keep the lowest of them
        # traced as a guard while the branch below it is still in the window: the gap test
        # of that branch needs its upper neighbour, or at a near-crossing just above
        # w_max it could step onto the neighbour's continuation unseen.
        while nact > 1 and (W[j, nact - 1] > w_drop and S[j, nact - 1] > 0.0
                            and W[j, nact - 2] > w_drop and S[j, nact - 2] > 0.0):
            end[nact - 1] = j + 1
            nact -= 1
        if nact == 1 and W[j, 0] > w_drop and S[j, 0] > 0.0:
            end[0] = j + 1
            nact = 0
        h = min(h_max, h * _step_factor(ok, err))  # ok here (one compiled version)
    for b in range(nact):
        end[b] = j + 1
    return status, j + 1, xs, W, S, end


@numba.njit(cache=True)
def _grown_flat(xs, W, S, dev, rows):
    """The per-branch storage with twice the rows, the first ``rows`` copied."""
    cap = 2 * xs.shape[0]
    xs2, W2, S2, dev2 = np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap)
    for i in range(rows):  # a loop: slice assignment cost 2 s of compiling here
        xs2[i] = xs[i]
        W2[i] = W[i]
        S2[i] = S[i]
        dev2[i] = dev[i]
    return xs2, W2, S2, dev2


def _gap_ok(xs, W, S, lo, hi, p, xn, wn, dev_j, side, gap_frac, margin, r, form, tab, newton_tol, maxit):
    """:func:`trace`'s gap test of a sample (xn, wn), reached by a corrector move dev_j,
    against a neighbouring branch traced in samples ``lo:hi`` (``side`` +1.0: the branch
    above, -1.0: below; a float, not a bool, so that Numba compiles one version, not
    one per literal): strictly ordered, and dev_j at most gap_frac of the gap.

    The neighbour's value is its cubic Hermite interpolant, trusted to ``margin`` (in w);
    closer calls solve the neighbour at xn by Newton from it, which must land within the
    margin. Returns the neighbour's search position for the next, larger xn (start with
    ``lo``) if the sample passes or the neighbour is not traced at xn, and -1 if it fails.
    """
    if hi - lo < 2 or xn < xs[lo] or xn > xs[hi - 1]:
        return p
    while p + 2 < hi and xs[p + 1] < xn:
        p += 1
    v, _ = _hermite(xn, xs[p], xs[p + 1], W[p], W[p + 1], S[p], S[p + 1])
    gap = side * (v - wn)
    if gap - margin > 0.0 and dev_j <= gap_frac * (gap - margin):
        return p
    ve, conv, _, _ = newton_w(xn, v, r, form, tab, newton_tol, maxit)
    if not conv or abs(ve - v) > margin:
        return -1
    gap = side * (ve - wn)
    if not (gap > 0.0 and dev_j <= gap_frac * gap):
        return -1
    return p


def trace_each(r, form, x_start, w_start, slope_start, curv_start, pre_x, pre_w, pre_s, w_drop,
               h_init, h_max, h_min, pred_tol, gap_frac, margin, newton_tol, maxit, cap, cap_max, x_cap, tab):
    """Trace each branch on its own steps, lowest first (:func:`trace`'s step control for
    one branch, and its gap test against the branch below, already traced: :func:`_gap_ok`;
    :func:`verify_each` applies it against the branch above afterwards).

    Lock-step tracing steps every branch at the smallest step any of them needs; here a
    smooth branch takes long steps while its neighbour resolves a near-crossing.

    Where it ends: a branch that is above ``w_drop`` and rising stays above it (what
    :func:`trace` assumes when it drops one). Let x_out(b) be the first sample where
    branch b is; its samples in the window lie before it. Branch b ends at its first
    sample above w_drop and rising at or beyond x_out(b - 1): so it is traced over
    every sample of branch b - 1 in the window (whose gap test needs it), and branch
    b - 1 over every sample of b in the window (those lie before x_out(b - 1), as
    w_b > w_{b-1}). Storage starts at ``cap`` samples and doubles when full, up to
    ``cap_max``.

    Returns (status, xs, W, S, dev, start): branch b owns samples ``start[b]:start[b+1]``
    of ``xs`` (x), ``W`` (w), ``S`` (dw/dx) and ``dev`` (|corrector - predictor| of the
    step that reached the sample, 0 at the first).
    """
    nb = w_start.shape[0]
    xs = np.empty(cap)
    W = np.empty(cap)
    S = np.empty(cap)
    dev = np.empty(cap)
    start = np.zeros(nb + 1, dtype=np.int64)
    n = 0
    x_out_below = -math.inf
    for b in range(nb):
        x_out = math.inf
        if n + 2 > xs.shape[0]:
            if 2 * xs.shape[0] > cap_max:
                return STATUS_CAPACITY, xs, W, S, dev, start
            xs, W, S, dev = _grown_flat(xs, W, S, dev, np.int64(n))  # not Literal[int](0)
        x = x_start
        w = w_start[b]
        s = slope_start[b]
        curv = curv_start[b]
        xs[n] = x
        W[n] = w
        S[n] = s
        dev[n] = 0.0
        n += 1
        h = h_init
        p_below = start[b - 1] if b > 0 else 0
        while True:
            if n + 1 > xs.shape[0]:
                if 2 * xs.shape[0] > cap_max:
                    start[b + 1] = n
                    return STATUS_CAPACITY, xs, W, S, dev, start
                xs, W, S, dev = _grown_flat(xs, W, S, dev, n)
            if x > x_cap:
                start[b + 1] = n
                return STATUS_RUNAWAY, xs, W, S, dev, start
            xn = x + h
            wp = w + s * h + 0.5 * curv * h * h
            if b == 0 and pre_x.shape[0] > 1 and xn <= pre_x[-1]:
                wn, sn = _pre_value(xn, pre_x, pre_w, pre_s)
                conv = True
            else:
                w_start_n = wp
                if n - start[b] >= 2:
                    # Newton starts from the cubic through the last two samples (values
                    # and slopes), closer than the quadratic predictor the step control
                    # measures against: one Newton step fewer where the steps are long
                    w_start_n, _ = _hermite(xn, xs[n - 2], xs[n - 1], W[n - 2], W[n - 1], S[n - 2], S[n - 1])
                wn, conv, sn, _ = newton_w(xn, w_start_n, r, form, tab, newton_tol, maxit, True)
            err = abs(wn - wp) / pred_tol if conv else math.inf
            # every branch has w > 0 for k > 0 (Newton can land on the mirror -w)
            ok = conv and wn > 0.0
            if ok and err <= 1.0 and b > 0:
                q = _gap_ok(xs, W, S, start[b - 1], start[b], p_below, xn, wn, abs(wn - wp), -1.0,
                            gap_frac, margin, r, form, tab, newton_tol, maxit)
                ok = q >= 0
                p_below = q if ok else p_below
            if not ok or err > 1.0:
                h *= _step_factor(ok, err)
                if h < h_min:
                    start[b + 1] = n
                    return STATUS_STEP_UNDERFLOW, xs, W, S, dev, start
                continue
            curv = (sn - s) / h
            xs[n] = xn
            W[n] = wn
            S[n] = sn
            dev[n] = abs(wn - wp)
            n += 1
            x, w, s = xn, wn, sn
            if w > w_drop and s > 0.0:
                x_out = min(x_out, x)
                if x >= x_out_below:
                    break
            h = min(h_max, h * _step_factor(ok, err))  # ok here (one compiled version)
        x_out_below = x_out
        start[b + 1] = n
    return STATUS_OK, xs, W, S, dev, start


def verify_each(xs, W, S, dev, start, r, form, tab, gap_frac, margin, newton_tol, maxit):
    """:func:`trace`'s acceptance test against the branch above, applied afterwards to
    branches traced apart (:func:`trace_each`, which applied it against the branch below
    as it went): at every sample of every branch where the next branch is traced, the two
    are strictly ordered and the step's corrector moved at most ``gap_frac`` of the
    distance to it (:func:`_gap_ok`, with ``margin``). Returns the index of the first
    sample that fails, or -1 if none does.
    """
    nb = start.shape[0] - 1
    for b in range(nb - 1):
        p = start[b + 1]
        for j in range(start[b] + 1, start[b + 1]):
            p = _gap_ok(xs, W, S, start[b + 1], start[b + 2], p, xs[j], W[j], dev[j], 1.0, gap_frac,
                        margin, r, form, tab, newton_tol, maxit)
            if p < 0:
                return j
    return -1


def _branch_w(x, x0, x1, w0, w1, s0, s1, r, form, tab, tol, maxit):
    """w on this branch at x: Newton in w started from the branch's Hermite interpolant."""
    guess, _ = _hermite(x, x0, x1, w0, w1, s0, s1)
    return newton_w(x, guess, r, form, tab, tol, maxit)


def _extremum(x0, x1, w0, w1, s0, s1, r, form, tab, rtol, newton_tol, maxit):
    """Zero of the branch slope in (x0, x1), where s0 and s1 differ in sign (Illinois)."""
    a, b, fa, fb = x0, x1, s0, s1
    side = 0
    xm = 0.5 * (a + b)
    wm = 0.5 * (w0 + w1)
    for _ in range(200):
        xm = (a * fb - b * fa) / (fb - fa)
        wm, conv, sm, _ = _branch_w(xm, x0, x1, w0, w1, s0, s1, r, form, tab, newton_tol, maxit)
        if not conv:
            return xm, wm, False
        if sm == 0.0 or (b - a) <= rtol * abs(xm):
            return xm, wm, True
        if (sm > 0.0) == (fa > 0.0):
            a, fa = xm, sm
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b, fb = xm, sm
            if side == 1:
                fa *= 0.5
            side = 1
    return xm, wm, (b - a) <= 1e3 * rtol * abs(xm)


def branch_nodes(xs, Wb, Sb, count, r, form, tab, rtol, newton_tol, maxit):
    """Samples of one branch with its slope extrema inserted: every node-to-node
    interval is monotone in w. Returns (x, w, s, ok)."""
    nx = np.empty(2 * count)
    nw = np.empty(2 * count)
    ns = np.empty(2 * count)
    m = 0
    ok = True
    for j in range(count):
        if j > 0 and Sb[j - 1] * Sb[j] < 0.0:
            xe, we, conv = _extremum(xs[j - 1], xs[j], Wb[j - 1], Wb[j], Sb[j - 1], Sb[j],
                                     r, form, tab, rtol, newton_tol, maxit)
            ok = ok and conv
            nx[m] = xe
            nw[m] = we
            ns[m] = 0.0
            m += 1
        nx[m] = xs[j]
        nw[m] = Wb[j]
        ns[m] = Sb[j]
        m += 1
    return nx[:m], nw[:m], ns[:m], ok


@numba.njit(cache=True)
def _hermite_inverse(wt, x0, x1, w0, w1, s0, s1):
    """The x in [x0, x1] where the branch's cubic Hermite interpolant (monotone there)
    equals wt: Newton's method in t = (x - x0)/(x1 - x0), kept inside its bracket."""
    h = x1 - x0
    # p(t) = w0 + c1 t + c2 t^2 + c3 t^3, the interpolant of _hermite
    c1 = h * s0
    c2 = 3.0 * (w1 - w0) - h * (2.0 * s0 + s1)
    c3 = 2.0 * (w0 - w1) + h * (s0 + s1)
    lo, hi = 0.0, 1.0
    incr = w1 > w0
    t = (wt - w0) / (w1 - w0)
    for _ in range(60):
        p = w0 + t * (c1 + t * (c2 + t * c3))
        dp = c1 + t * (2.0 * c2 + 3.0 * t * c3)
        if (p < wt) == incr:
            lo = t
        else:
            hi = t
        tn = t - (p - wt) / dp if dp != 0.0 else math.nan
        if not lo <= tn <= hi:  # (NaN too) bisect instead
            t = 0.5 * (lo + hi)
            continue
        # a small Newton step: the new iterate is exact to about its square
        done = abs(tn - t) <= SEED_TOL
        t = tn
        if done:
            break
    return x0 + h * t


@numba.njit(cache=True)
def _neighbour_span(nx, nw, lo, hi, p, xa, xb):
    """Smallest and largest w of a neighbouring branch (nodes ``lo:hi``, monotone between
    nodes) on [xa, xb], from its nodes strictly outside and inside that range.

    ``p`` is a node index at or before the answer's first node (the search resumes
    there: callers ask for increasing xa). Returns (w_min, w_max, p, covered); covered
    is False where the branch has no node before xa or none after xb.
    """
    if hi - lo < 2 or nx[lo] >= xa:
        return 0.0, 0.0, p, False
    p = max(p, lo)
    while p + 1 < hi and nx[p + 1] < xa:
        p += 1
    wmin = nw[p]
    wmax = nw[p]
    q = p + 1
    while q < hi and nx[q] <= xb:
        wmin = min(wmin, nw[q])
        wmax = max(wmax, nw[q])
        q += 1
    if q >= hi:
        return 0.0, 0.0, p, False
    return min(wmin, nw[q]), max(wmax, nw[q]), p, True


def _solve_on_interval(wt, x0, x1, w0, w1, s0, s1, r, form, tab, rtol, newton_tol, maxit,
                       isolated=False):
    """The root of w_branch(x) = wt in [x0, x1] (monotone there).

    Fast path: Newton in x on D(x, wt) from the Hermite estimate, accepted only if it
    stays in the interval and the branch value at the result is wt (so it cannot have
    jumped to a neighbouring branch). That last check is skipped when ``isolated``: no
    other branch takes the interval's values of w there (:func:`_isolated`), so a root
    at wt in the interval is this branch's. Otherwise a safeguarded Newton (bisection
    fallback) on g(x) = w_branch(x) - wt. Returns (x, dw/dx, converged, backward error,
    resolution bound): the bound from det3n where the slope and residual were taken
    (within 1e-14 of x; NaN where the family forms it apart, or at a cutoff's node).
    """
    if wt == w0:
        if x0 == 0.0:  # a cutoff: exact, from the k = 0 factors
            return x0, s0, True, 0.0, math.nan
        # a sample is a root in w to newton_tol, but its slope may come from the iterate
        # before Newton's last step (newton_w's early stop): slope, residual and bound taken here
        D, Dx, Dw, nz = det3n(x0, wt, r, form, tab)
        if Dw != 0.0 and math.isfinite(D):
            return x0, -Dx / Dw, True, _backward_error(x0, wt, D, Dx, Dw), nz
    xg = _hermite_inverse(wt, x0, x1, w0, w1, s0, s1)
    # fast path
    x = xg
    xl = x  # where D, Dx, Dw (and the bound nz) were last evaluated
    conv = False
    step = math.inf
    D, Dx, Dw, nz = 0.0, 0.0, 0.0, math.nan
    for _ in range(maxit):
        D, Dx, Dw, nz = det3n(x, wt, r, form, tab)
        if Dx == 0.0 or not math.isfinite(D):
            break
        step = D / Dx
        xl = x
        x -= step
        if abs(step) <= rtol * abs(x):
            conv = True
            break
    span = x1 - x0
    if conv and x0 - X_SLACK * span <= x <= x1 + X_SLACK * span:
        # Same branch? (Known where no other branch reaches the interval's band.) One Newton
        # step in w from the branch's own (Hermite) value must land on wt: from a guess that
        # close it lands on the branch's root. If it does not, the full iteration decides
        # (a poor guess only costs time).
        same = isolated
        if not same:
            wg, _ = _hermite(x, x0, x1, w0, w1, s0, s1)
            Dg, _, Dwg = det3(x, wg, r, form, tab)
            same = (Dwg != 0.0 and math.isfinite(Dg)
                    and abs(wg - Dg / Dwg - wt) <= 1e3 * newton_tol * max(1.0, wt))
        if not same:
            wb, c2, sb, _ = _branch_w(x, x0, x1, w0, w1, s0, s1, r, form, tab, newton_tol, maxit)
            same = c2 and abs(wb - wt) <= 1e3 * newton_tol * max(1.0, wt)
        if same:
            if abs(step) > 1e-14 * abs(x):  # slope, residual and bound at the final x
                xl = x
                D, Dx, Dw, nz = det3n(x, wt, r, form, tab)
            if Dw != 0.0:  # (else at xl, within 1e-14 of x: the same to round-off)
                return x, -Dx / Dw, True, _backward_error(xl, wt, D, Dx, Dw), nz
    # robust path: safeguarded Newton on g(x) = w_branch(x) - wt
    a, b = x0, x1
    ga = w0 - wt
    x = xg
    conv = False
    for _ in range(200):
        wb, c2, sb, _ = _branch_w(x, x0, x1, w0, w1, s0, s1, r, form, tab, newton_tol, maxit)
        if not c2:
            break
        g = wb - wt
        if g == 0.0:
            conv = True
            break
        if (g > 0.0) == (ga > 0.0):
            a, ga = x, g
        else:
            b = x
        xn = x - g / sb if sb != 0.0 else 0.5 * (a + b)
        if not (min(a, b) < xn < max(a, b)):
            xn = 0.5 * (a + b)
        if abs(xn - x) <= rtol * abs(xn) or abs(b - a) <= rtol * abs(xn):
            x = xn
            conv = True
            break
        x = xn
    D, Dx, Dw, nz = det3n(x, wt, r, form, tab)
    if Dw == 0.0:  # underflow: no slope, so no root to report
        return x, math.nan, False, math.inf, nz
    return x, -Dx / Dw, conv, _backward_error(x, wt, D, Dx, Dw), nz


@numba.njit(cache=True)
def _backward_error(x, w, D, Dx, Dw):
    """|D| / (|x D_x| + |w D_w|): the relative change of (k, omega) that would zero D."""
    den = abs(x * Dx) + abs(w * Dw)
    if den == 0.0:
        return math.inf if D != 0.0 else 0.0
    return abs(D) / den


@numba.njit(cache=True)
def _before(wq_sorted, j, v, right):
    """Whether query j lies before v's place (np.searchsorted's side "right" if ``right``
    is 1.0, "left" if 0.0: a float, as :func:`_gap_ok`'s side)."""
    return wq_sorted[j] <= v if right > 0.0 else wq_sorted[j] < v


@numba.njit(cache=True)
def _gallop(wq_sorted, v, p, right):
    """np.searchsorted(wq_sorted, v, side) ("right" if ``right`` is 1.0), searched outward from
    index p: galloping, then bisection in the last gap (a branch's node values change
    little from node to node, so the answer is near the previous node's)."""
    n = wq_sorted.shape[0]
    p = min(max(p, 0), n)
    if p < n and _before(wq_sorted, p, v, right):
        lo, step = p, 1  # the answer is in (lo, n]
        hi = lo + 1
        while hi < n and _before(wq_sorted, hi, v, right):
            lo = hi
            step *= 2
            hi = lo + step
        hi = min(hi, n)
    else:
        hi, step = p, 1  # the answer is in [0, hi]
        lo = hi - 1
        while lo >= 0 and not _before(wq_sorted, lo, v, right):
            hi = lo
            step *= 2
            lo = hi - step
        lo = max(lo, -1)
    # invariant: query lo before v (or lo = -1), query hi not (or hi = n)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if _before(wq_sorted, mid, v, right):
            lo = mid
        else:
            hi = mid
    return hi


@numba.njit(cache=True)
def _query_ranges(wq_sorted, nodes_w, node_start):
    """For every node interval (i, i + 1) of a branch, the indices [first[i], stop[i]) of
    the sorted queries whose root lies in it (other entries 0), each node placed among
    the queries by galloping from the previous node's place.

    Half-open in x: a query equal to the interval's first node value belongs to it, one
    equal to its last node value to the next interval (so no root is counted twice).
    """
    n = nodes_w.shape[0]
    left = np.empty(n, dtype=np.int64)  # np.searchsorted(wq_sorted, node w), both sides
    right = np.empty(n, dtype=np.int64)
    first = np.zeros(n, dtype=np.int64)
    stop = np.zeros(n, dtype=np.int64)
    for b in range(node_start.shape[0] - 1):
        p = np.int64(0)  # not Literal[int](0): one compiled _gallop
        for i in range(node_start[b], node_start[b + 1]):
            p = _gallop(wq_sorted, nodes_w[i], p, 0.0)
            left[i] = p
            right[i] = _gallop(wq_sorted, nodes_w[i], p, 1.0)
        for i in range(node_start[b], node_start[b + 1] - 1):
            if nodes_w[i + 1] > nodes_w[i]:
                first[i], stop[i] = left[i], left[i + 1]
            else:
                first[i], stop[i] = right[i + 1], right[i]
    return first, stop


@numba.njit(cache=True)
def _isolated(b, i, nodes_x, nodes_w, node_start, p_below, p_above, newton_tol, x_exact0):
    """Whether no branch but b takes a value of w in the band of its node interval i
    (nodes i, i+1) for any x of the interval (with X_SLACK).

    Branches are ordered (w_{b-1} < w_b < w_{b+1} at every k > 0, and the lowest traced
    branch is the lowest there is), so it is enough that the branch below stays under
    the band and the branch above over it; each is monotone between its nodes, so its
    nodes bound it. Branch b + 1 must be traced over the whole interval (the highest
    traced branch never is isolated). Branch 0's nodes below ``x_exact0`` interpolate
    its nodes solved apart (F(1,1) near the origin) rather than being roots: no bound there.
    Returns (isolated, p_below, p_above), the neighbours' search positions for the next
    interval.
    """
    nb = node_start.shape[0] - 1
    x0, x1 = nodes_x[i], nodes_x[i + 1]
    slack = X_SLACK * (x1 - x0)
    xa, xb = x0 - slack, x1 + slack
    w_lo, w_hi = min(nodes_w[i], nodes_w[i + 1]), max(nodes_w[i], nodes_w[i + 1])
    # the neighbours' node values are roots to newton_tol: a margin far above that
    margin = 1e3 * newton_tol * max(1.0, w_hi)
    if b + 1 >= nb:
        return False, p_below, p_above
    a_min, _, p_above, covered = _neighbour_span(nodes_x, nodes_w, node_start[b + 1], node_start[b + 2],
                                                 p_above, xa, xb)
    if not covered or a_min <= w_hi + margin:
        return False, p_below, p_above
    if b == 1 and xa < x_exact0:
        return False, p_below, p_above
    if b > 0:
        _, b_max, p_below, covered = _neighbour_span(nodes_x, nodes_w, node_start[b - 1], node_start[b],
                                                     p_below, xa, xb)
        if not covered or b_max >= w_lo - margin:
            return False, p_below, p_above
    return True, p_below, p_above


def solve_queries(wq_sorted, nodes_x, nodes_w, nodes_s, node_start, r, form, tab, rtol,
                  newton_tol, maxit, x_exact0):
    """All roots at the sorted frequencies ``wq_sorted`` on every branch (``x_exact0``:
    where branch 0's nodes become roots, :func:`_isolated`; 0 for all of them).

    Branch b owns nodes ``node_start[b]:node_start[b+1]``. Returns arrays per root:
    (query index, branch, x, dw/dx, converged, backward error, resolution bound or NaN).
    """
    nb = node_start.shape[0] - 1
    first, stop = _query_ranges(wq_sorted, nodes_w, node_start)
    total = int(np.sum(stop - first))
    qi = np.empty(total, dtype=np.int64)
    br = np.empty(total, dtype=np.int64)
    xr = np.empty(total)
    sr = np.empty(total)
    cv = np.empty(total, dtype=np.bool_)
    be = np.empty(total)
    nzr = np.empty(total)
    n = 0
    for b in range(nb):
        p_below = node_start[max(b - 1, 0)]
        p_above = node_start[min(b + 1, nb - 1)]
        for i in range(node_start[b], node_start[b + 1] - 1):
            lo, hi = first[i], stop[i]
            if hi == lo:
                continue
            isolated, p_below, p_above = _isolated(b, i, nodes_x, nodes_w, node_start, p_below,
                                                   p_above, newton_tol, x_exact0)
            for q in range(lo, hi):
                x, s, c, e, nz = _solve_on_interval(wq_sorted[q], nodes_x[i], nodes_x[i + 1],
                                                nodes_w[i], nodes_w[i + 1], nodes_s[i],
                                                nodes_s[i + 1], r, form, tab, rtol, newton_tol, maxit,
                                                isolated)
                qi[n] = q
                br[n] = b
                xr[n] = x
                sr[n] = s
                cv[n] = c
                be[n] = e
                nzr[n] = nz
                n += 1
    return qi, br, xr, sr, cv, be, nzr


@numba.njit(cache=True)
def order_by_query(query, x, n_queries):
    """The permutation that orders roots by query index, then by x (ties by index): what
    np.lexsort((x, query)) gives, by a counting sort on the query and an insertion sort
    by x within each query. The roots come branch by branch, and at one frequency a
    higher branch mostly has the smaller k, so each query's roots are placed last one
    first: nearly in order already, which is where an insertion sort is fast."""
    count = np.zeros(n_queries + 1, dtype=np.int64)
    for q in query:
        count[q + 1] += 1
    for q in range(n_queries):
        count[q + 1] += count[q]
    idx = np.empty(query.shape[0], dtype=np.int64)
    fill = count[:-1].copy()
    for i in range(query.shape[0] - 1, -1, -1):
        idx[fill[query[i]]] = i
        fill[query[i]] += 1
    for q in range(n_queries):
        for a in range(count[q] + 1, count[q + 1]):
            v = idx[a]
            c = a - 1
            while c >= count[q] and (x[idx[c]] > x[v] or (x[idx[c]] == x[v] and idx[c] > v)):
                idx[c + 1] = idx[c]
                c -= 1
            idx[c + 1] = v
    return idx


def values_at_x(xq, nodes_x, nodes_w, nodes_s, node_start, r, form, tab, newton_tol, maxit):
    """w and dw/dx of every branch at each x of ``xq`` inside the branch's node range
    (Newton in w from its Hermite interpolant). Returns (W, S, converged), shape
    (queries, branches); NaN where a branch does not reach x."""
    nb = node_start.shape[0] - 1
    nq = xq.shape[0]
    W = np.full((nq, nb), np.nan)
    S = np.full((nq, nb), np.nan)
    C = np.zeros((nq, nb), dtype=np.bool_)
    for b in range(nb):
        lo = node_start[b]
        hi = node_start[b + 1]
        if hi - lo < 2:
            continue
        for q in range(nq):
            x = xq[q]
            if x < nodes_x[lo] or x > nodes_x[hi - 1]:
                continue
            i = lo + np.searchsorted(nodes_x[lo:hi], x) - 1
            i = min(max(i, lo), hi - 2)
            w, conv, s, _ = _branch_w(x, nodes_x[i], nodes_x[i + 1], nodes_w[i], nodes_w[i + 1],
                                      nodes_s[i], nodes_s[i + 1], r, form, tab, newton_tol, maxit)
            W[q, b] = w
            S[q, b] = s
            C[q, b] = conv
    return W, S, C

