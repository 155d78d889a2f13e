"""The root queries' helpers, each against a plain reference: the cubic seed against the
Hermite interpolant it inverts, the neighbour test against a brute-force scan, the
root ordering against np.lexsort, and the trace's growing storage against one that
never has to grow."""

import math

import numpy as np
import pytest

from pochhammer import _continuation as C
from pochhammer import _kernels as K
from pochhammer import _tracer as T
from pochhammer._rod import speed_ratio_squared


def _monotone_interval(rng):
    """Random node pair whose cubic Hermite interpolant is monotone (slopes of one sign
    and at most 3x the secant: the Fritsch-Carlson condition)."""
    x0 = rng.uniform(0.0, 10.0)
    h = rng.uniform(1e-4, 0.1)
    sign = rng.choice([-1.0, 1.0])
    secant = sign * rng.uniform(0.1, 3.0)
    s0, s1 = secant * rng.uniform(0.0, 3.0, 2)
    w0 = rng.uniform(1.0, 50.0)
    return x0, x0 + h, w0, w0 + secant * h, s0, s1


def test_the_cubic_seed_is_where_the_interpolant_takes_the_value():
    rng = np.random.default_rng(7)
    for _ in range(2000):
        x0, x1, w0, w1, s0, s1 = _monotone_interval(rng)
        wt = w0 + rng.uniform(0.0, 1.0) * (w1 - w0)
        x = C._hermite_inverse(wt, x0, x1, w0, w1, s0, s1)
        assert x0 <= x <= x1
        val, _ = C._hermite(x, x0, x1, w0, w1, s0, s1)
        # the seed's error, as a change of w: far below the interpolant's own (~1e-4)
        assert abs(val - wt) <= 1e-12 * max(1.0, abs(wt))


def _brute_isolated(b, i, nx, nw, starts):
    """The same test by brute force: every neighbour node whose segment touches the
    interval (slack included) must lie off the band, and the branch above must be
    traced across it."""
    nb = starts.size - 1
    x0, x1 = nx[i], nx[i + 1]
    slack = C.X_SLACK * (x1 - x0)
    lo_w, hi_w = min(nw[i], nw[i + 1]), max(nw[i], nw[i + 1])
    margin = 1e3 * 1e-14 * max(1.0, hi_w)
    for c, above in ((b + 1, True), (b - 1, False)):
        if c < 0:
            continue
        if c >= nb:
            return False
        cx, cw = nx[starts[c]:starts[c + 1]], nw[starts[c]:starts[c + 1]]
        if cx.size < 2 or cx[0] >= x0 - slack or cx[-1] <= x1 + slack:
            return False
        for j in range(cx.size - 1):
            if cx[j + 1] < x0 - slack or cx[j] > x1 + slack:
                continue  # segment entirely outside
            for v in (cw[j], cw[j + 1]):
                if (above and v <= hi_w + margin) or (not above and v >= lo_w - margin):
                    return False
    return True


def test_isolation_agrees_with_a_brute_force_scan():
    rng = np.random.default_rng(3)
    for trial in range(200):
        nb = rng.integers(1, 5)
        xs, ws, starts = [], [], [0]
        for b in range(nb):
            n = rng.integers(2, 12)
            start = rng.uniform(0.0, 0.3) if b else 0.0
            x = np.concatenate([[start], np.sort(rng.uniform(start, 1.0, n - 1))])
            # ordered branches, sometimes close enough to enter a neighbour's band
            w = b * rng.uniform(0.2, 2.0) + np.cumsum(rng.uniform(-0.3, 0.3, n))
            xs.append(x)
            ws.append(w)
            starts.append(starts[-1] + n)
        nx, nw = np.concatenate(xs), np.concatenate(ws)
        starts = np.asarray(starts, dtype=np.int64)
        for b in range(nb):
            p_below, p_above = starts[max(b - 1, 0)], starts[min(b + 1, nb - 1)]
            for i in range(starts[b], starts[b + 1] - 1):
                got, p_below, p_above = C._isolated(b, i, nx, nw, starts, p_below, p_above, 1e-14, 0.0)
                assert got == _brute_isolated(b, i, nx, nw, starts), (trial, b, i)


def test_the_highest_traced_branch_is_never_isolated():
    nx = np.array([0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0])
    nw = np.array([1.0, 1.1, 1.2, 1.3, 5.0, 5.1, 5.2, 5.3])
    starts = np.array([0, 4, 8], dtype=np.int64)
    assert C._isolated(0, 1, nx, nw, starts, 0, 4, 1e-14, 0.0)[0]  # far below branch 1: clear
    assert not C._isolated(1, 5, nx, nw, starts, 0, 4, 1e-14, 0.0)[0]  # nothing traced above it
    nw[6] = 1.15  # branch 1 dips into the band of branch 0's interval 1
    assert not C._isolated(0, 1, nx, nw, starts, 0, 4, 1e-14, 0.0)[0]


def test_branch_0_bounds_nothing_where_its_nodes_interpolate_mpmath_ones():
    # F(1,1) below the end of its mpmath start: its nodes there are not roots
    nx = np.tile(np.arange(5.0), 3)
    nw = np.concatenate([1.0 + 0.1 * np.arange(5), 5.0 + 0.1 * np.arange(5), 9.0 + 0.1 * np.arange(5)])
    starts = np.array([0, 5, 10, 15], dtype=np.int64)
    assert C._isolated(1, 6, nx, nw, starts, 0, 10, 1e-14, 0.0)[0]  # branch 1, x from 1 to 2
    assert not C._isolated(1, 6, nx, nw, starts, 0, 10, 1e-14, 1.5)[0]
    assert C._isolated(1, 7, nx, nw, starts, 0, 10, 1e-14, 1.5)[0]  # x from 2: beyond x_exact0
    assert C._isolated(2, 11, nx, nw, starts, 5, 10, 1e-14, 1.5)[0] is False  # the top one


def test_roots_are_ordered_as_lexsort_orders_them():
    rng = np.random.default_rng(11)
    for n_q in (1, 7, 300):
        q = rng.integers(0, n_q, 2000)
        x = rng.choice(rng.uniform(0.0, 5.0, 50), 2000)  # many equal x: ties keep their order
        assert np.array_equal(K.order_by_query(q, x, n_q), np.lexsort((x, q)))


@pytest.mark.parametrize("order,eta", [(0, 0.0), (1, 0.0), (0, 0.5)])
def test_the_trace_grows_its_storage_without_changing_a_sample(order, eta):
    r = speed_ratio_squared(0.3)
    original = T.TRACE_FIRST_STORAGE, T.TRACE_STORAGE_PER_W
    try:
        big, _ = T._trace(r, 15.0, rtol=1e-12, order=order, eta=eta)
        T.TRACE_FIRST_STORAGE, T.TRACE_STORAGE_PER_W = 3, 0  # grows many times
        small, _ = T._trace(r, 15.0, rtol=1e-12, order=order, eta=eta)
    finally:
        T.TRACE_FIRST_STORAGE, T.TRACE_STORAGE_PER_W = original
    for name in ("nodes_x", "nodes_w", "nodes_s", "node_start"):
        assert np.array_equal(getattr(big, name), getattr(small, name))
    assert big.nodes_x.size > 100 and math.isfinite(big.nodes_w.sum())


def test_query_ranges_are_the_searchsorted_ranges():
    rng = np.random.default_rng(5)
    wq = np.sort(np.concatenate([rng.uniform(0.0, 10.0, 300), [2.5, 2.5, 2.5, 7.0]]))
    # branches that rise, fall and jump, with node values on, between and beyond the queries
    nw = np.concatenate([np.cumsum(rng.normal(0.0, 0.3, 200)) + 5.0, rng.uniform(-1.0, 11.0, 50),
                         [2.5, 2.5, 7.0, -3.0, 13.0, 2.5]])
    starts = np.array([0, 200, 250, nw.size], dtype=np.int64)
    first, stop = C._query_ranges(wq, nw, starts)
    left, right = np.searchsorted(wq, nw, "left"), np.searchsorted(wq, nw, "right")
    for b in range(starts.size - 1):
        for i in range(starts[b], starts[b + 1] - 1):
            # rising: [w_i, w_i+1) holds the queries; falling: (w_i+1, w_i]
            want = (left[i], left[i + 1]) if nw[i + 1] > nw[i] else (right[i + 1], right[i])
            assert (first[i], stop[i]) == want, (b, i)
        assert first[starts[b + 1] - 1] == stop[starts[b + 1] - 1] == 0  # a branch's last node


def _each(r, w_max, order=0, eta=0.0):
    """The per-branch samples of _trace's first stage, and what verify_each needs."""
    form = T._form(r, order, eta)
    kern = K.family(form)
    w_inc = T.INCLUDE_FACTOR * w_max + 1.0
    cut = T.cutoffs_dimensionless(r, w_inc)
    w0 = np.concatenate([[0.0], cut])
    s0 = np.zeros_like(w0)
    s0[0] = math.sqrt(2.0 * (1.0 + T.poisson_ratio_of(r)))
    tab = T._table(r, eta, order, 4.0 * w_inc + 10.0)
    e = np.empty(0)
    status, xs, W, S, dev, first = kern.trace_each(
        r, form, 0.0, w0, s0, np.zeros_like(w0), e, e, e, w_max * (1 + 1e-12), 1e-3, T.MAX_STEP,
        T.MIN_STEP, T.PREDICTOR_TOL, T.GAP_FRACTION, T.VERIFY_MARGIN, T.NEWTON_TOL, T.MAX_ITER, 64, 10**8,
        10.0 * w_inc, tab)
    assert status == K.STATUS_OK
    return kern, form, tab, xs, W, S, dev, first


def test_verification_passes_the_traced_branches_and_catches_a_jump():
    r = speed_ratio_squared(0.3)
    kern, form, tab, xs, W, S, dev, first = _each(r, 20.0)
    args = (r, form, tab, T.GAP_FRACTION, T.VERIFY_MARGIN, T.NEWTON_TOL, T.MAX_ITER)
    assert kern.verify_each(xs, W, S, dev, first, *args) == -1
    # branch 2 (L(0,3)) "steps onto" branch 3 from its 20th sample on, as a trace that
    # jumped at a near-crossing would: its samples are branch 3's values there
    b, j0 = 2, first[2] + 20
    Wj, Sj = W.copy(), S.copy()
    for j in range(j0, first[b + 1]):
        lo, hi = first[b + 1], first[b + 2]
        if not xs[lo] <= xs[j] <= xs[hi - 1]:
            break
        p = lo + np.searchsorted(xs[lo:hi], xs[j]) - 1
        p = min(max(p, lo), hi - 2)
        Wj[j], Sj[j] = C._hermite(xs[j], xs[p], xs[p + 1], W[p], W[p + 1], S[p], S[p + 1])
    bad = kern.verify_each(xs, Wj, Sj, dev, first, *args)
    assert first[b] <= bad and (bad >= j0 or bad >= first[b + 1])


@pytest.mark.parametrize("nu,order,eta,w_max", [
    (0.3, 0, 0.0, 60.0), (3e-5, 0, 0.0, 20.0), (-0.99, 0, 0.0, 20.0), (0.49, 0, 0.0, 40.0),
    (0.3, 1, 0.0, 30.0), (0.3, 3, 0.0, 30.0), (0.3, 0, 0.5, 30.0), (0.3, 1, 0.5, 20.0),
    (-0.5, 2, 0.9, 20.0), (0.3, 1, 0.97, 10.0), (0.3, 0, 0.5, 100.0)])
def test_each_branch_on_its_own_steps_gives_the_lock_step_roots(nu, order, eta, w_max):
    r = speed_ratio_squared(nu)
    w = np.linspace(0.01, w_max, 400)
    try:
        T.TRACE_EACH = False
        ref = T.solve_roots(r, w, order=order, eta=eta)
    finally:
        T.TRACE_EACH = True
    got = T.solve_roots(r, w, order=order, eta=eta)
    assert np.array_equal(got.query, ref.query) and np.array_equal(got.mode, ref.mode)
    assert got.converged.all() and ref.converged.all()
    assert np.max(np.abs(got.x - ref.x) / np.maximum(ref.x, 1e-300)) <= 4e-12
    assert np.max(np.abs(got.slope - ref.slope)) <= 1e-10


def test_where_a_lone_branch_would_jump_the_lock_step_trace_is_used():
    # the pipe's L(0,n) at eta 0.5 to w 100: a lower branch steps onto the curve of the
    # one above, the next branch cannot pass it, and the whole set is traced in lock-step
    br, _ = T._trace(speed_ratio_squared(0.3), 100.0, rtol=1e-12, eta=0.5)
    assert br.lock_step


def test_the_study_range_is_traced_branch_by_branch():
    # the point of trace_each: that its test passes where nothing is hard
    for nu, w_max in ((0.3, 20.0), (0.3, 200.0), (0.25, 50.0)):
        br, _ = T._trace(speed_ratio_squared(nu), w_max, rtol=1e-12)
        assert not br.lock_step
