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
                got, p_below, p_above = C._isolated(b, i, nx, nw, starts, p_below, p_above, 1e-14)
                assert got == _brute_isolated(b, i, nx, nw, starts), (trial, b, i)


def test_the_highest_traced_branch_is_never_isolated():
    nx = np.array([0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0])
    nw = np.array([1.0, 1.1, 1.2, 1.3, 5.0, 5.1, 5.2, 5.3])
    starts = np.array([0, 4, 8], dtype=np.int64)
    assert C._isolated(0, 1, nx, nw, starts, 0, 4, 1e-14)[0]  # far below branch 1: clear
    assert not C._isolated(1, 5, nx, nw, starts, 0, 4, 1e-14)[0]  # nothing traced above it
    nw[6] = 1.15  # branch 1 dips into the band of branch 0's interval 1
    assert not C._isolated(0, 1, nx, nw, starts, 0, 4, 1e-14)[0]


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
