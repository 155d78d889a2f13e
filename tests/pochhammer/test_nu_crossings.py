"""Near nu = 0 the plane P-wave line crosses the other branches with gaps of order nu
(exactly at nu = 0 it is a root of its own): every root there is right to its
conditioning, or flagged, or refused, and does not depend on the other frequencies asked
for. The reference is an mpmath oracle written apart from the tracer (mp_oracle.py),
which splits close pairs down to 1e-12 x.

At nu = 0 the line w = sqrt(2) x meets the rest where J1'(x) = 0: x = 1.8412, 5.3314,
8.5363 (w = 2.6038, 7.5397, 12.0722), the three crossings tested here.
"""

import math

import numpy as np
import pytest
from mp_oracle import roots_at_w
from oracles import r_of

from pochhammer._tracer import TracerError, solve_roots

CROSSINGS = (1.8411837813406593, 5.331442773525033, 8.536316366346286)  # zeros of J1'
EPS = np.finfo(float).eps
#: Agreement with the oracle: 1e-10 relative, or 64 eps times the root's condition number
#: max(x / gap to the nearest other root, |w / (x dw/dx)|) where that is larger (a close
#: pair, or a root just above a cutoff where dw/dx -> 0).
BASE_RTOL, COND_FACTOR = 1e-10, 64 * EPS


def _check(nu, w, x_window):
    r = r_of(nu)
    xs, ss = roots_at_w(r, w, windows=[(x_window * (1 - 3e-3), x_window * (1 + 3e-3))],
                        window_points=600)
    xo = np.array([float(v) for v in xs])
    so = np.array([float(v) for v in ss])
    try:
        got = solve_roots(r, np.array([w]), strict=False)
    except TracerError:
        return  # refused: allowed, never wrong
    assert got.x.size == xo.size, (nu, w, got.x, xo)
    gap = np.array([np.min(np.abs(np.delete(xo, i) - xo[i])) if xo.size > 1 else np.inf
                    for i in range(xo.size)])
    kappa = np.maximum(xo / gap, np.abs(w / (xo * so)))
    tol = BASE_RTOL + COND_FACTOR * kappa
    ok = got.converged
    assert np.all(np.abs(got.x[ok] - xo[ok]) <= tol[ok] * xo[ok]), (nu, w, got.x, xo)
    assert np.all(np.abs(got.slope[ok] - so[ok]) <= 10 * tol[ok]), (nu, w, got.slope, so)
    # the same roots whatever else is asked for (the trace then reaches other frequencies)
    for others in ([w * (1 - 1e-3), w, w * (1 + 1e-3)], [w, 2 * w], [0.5 * w, w]):
        again = solve_roots(r, np.array(others), strict=False)
        sel = again.query == others.index(w)
        both = ok & again.converged[sel]
        assert sel.sum() == xo.size
        assert np.all(np.abs(again.x[sel][both] - xo[both]) <= tol[both] * xo[both])


def test_the_silent_wrong_root_of_the_fuzz_is_gone():
    """nu = 3.16e-5 near the first crossing: L(0,1) was returned at k a = 1.84121898
    (c_g 2167.7 m/s, residual 4.3e-6) marked converged; the truth is 1.84124200."""
    nu, w = 3.1622776601683795e-05, 2.603868244514281
    got = solve_roots(r_of(nu), np.array([w]))
    assert got.mode.tolist() == [2, 2, 1]
    assert got.x[-1] == pytest.approx(1.8412420041873332, rel=1e-12)
    assert np.all(got.residual < 1e-15)
    _check(nu, w, CROSSINGS[0])


@pytest.mark.slow
@pytest.mark.parametrize("nu", [1e-12, -1e-10, 1e-8, -1e-6, 3.1622776601683795e-05, -1e-4, 1e-3])
@pytest.mark.parametrize("xc", CROSSINGS, ids=["first", "second", "third"])
def test_roots_near_the_nu0_crossings_against_mpmath(nu, xc):
    for d in (-1e-4, -1e-5, 0.0, 1e-5, 1.8e-5, 1e-4):
        _check(nu, math.sqrt(2) * xc * (1 + d), xc)
