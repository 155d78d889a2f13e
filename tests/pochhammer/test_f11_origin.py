"""F(1,1) near the origin in double precision, from the 3x3 over w^2, against the
flexural oracle written apart (flex_oracle: the plain determinant of the traction matrix
from mpmath's complex Bessel functions, roots by bisection in mpmath)."""

import math

import mpmath
import numpy as np
import pytest
from flex_oracle import det_mp
from mp_oracle import _bisect

from pochhammer import _tracer as T
from pochhammer._f11_origin import f11_det
from pochhammer._rod import speed_ratio_squared

NUS = (-0.9, -0.5, 0.0, 0.3, 0.49)


def _oracle_root(r, w, x_guess, dps=60):
    """F(1,1)'s x at w, bisected in mpmath within +-5 % of the guess (where it is the only
    root: below the first cutoff F(1,1) is the only branch; the bracket must hold a sign
    change of the oracle, so a guess that far off fails the test)."""
    with mpmath.workdps(dps):
        f = lambda t: det_mp(1, t, w, r)  # noqa: E731
        a, b = mpmath.mpf(0.95 * x_guess), mpmath.mpf(1.05 * x_guess)
        assert f(a) * f(b) < 0
        return _bisect(f, a, b, f(a), mpmath.mpf(10) ** (-dps + 8))


def _oracle_slope(r, w, x, dps=60):
    """dw/dx of the oracle's branch at its root: -D_x / D_w by mpmath differentiation."""
    with mpmath.workdps(dps):
        xm, wm = mpmath.mpf(x), mpmath.mpf(w)
        dx = mpmath.diff(lambda t: det_mp(1, t, wm, r), xm)
        dw = mpmath.diff(lambda t: det_mp(1, xm, t, r), wm)
        return float(-dx / dw)


@pytest.mark.parametrize("nu", NUS)
def test_low_f11_roots_in_double_precision_match_the_oracle(nu):
    r = speed_ratio_squared(nu)
    w_d = T._f11_start(r)[1][-1]  # below it F(1,1) used to be solved in mpmath
    w = np.geomspace(2e-3, 0.98 * w_d, 5)
    roots = T.solve_roots(r, w, order=1)
    for q, wq in enumerate(w):
        x = roots.x[(roots.query == q) & (roots.mode == 1)]
        assert x.size == 1 and roots.converged[(roots.query == q) & (roots.mode == 1)].all()
        xr = _oracle_root(r, float(wq), float(x[0]))
        assert abs(x[0] - float(xr)) <= 2e-12 * float(xr)
        # from w = 0.01 (k a >= 0.1) the double-precision path takes it, not mpmath
        got = T._f11_origin_root(r, float(wq), float(x[0]) * 1.001, T.RTOL, T.MAX_ITER)
        assert got is not None or wq < 1e-2, (nu, wq)
        if got is not None:
            assert abs(got[0] - float(xr)) <= 2e-12 * float(xr)
        s = roots.slope[(roots.query == q) & (roots.mode == 1)][0]
        assert abs(s - _oracle_slope(r, float(wq), xr)) <= 1e-10 * abs(s)


def test_the_quotient_has_the_determinants_roots_and_no_w_squared_factor():
    # D~ at a point with w -> 0 stays of order one where the 3x3 (and the oracle) vanish
    # like w^2: the factor is divided out, not cancelled
    r = speed_ratio_squared(0.3)
    x = 0.2
    vals = [abs(f11_det(x, w, r)[0]) for w in (1e-2, 1e-4, 1e-6)]
    assert max(vals) / min(vals) < 1.5
    with mpmath.workdps(40):
        ratios = [abs(det_mp(1, x, w, r)) / w ** 2 for w in (1e-2, 1e-4, 1e-6)]
    assert float(max(ratios) / min(ratios)) < 1.5


def test_where_the_quotient_does_not_resolve_the_root_mpmath_takes_it():
    # at k a ~ 0.004 (nu = 0.3) the quotient's rounding bound is ~5e-11, above rtol
    r = speed_ratio_squared(0.3)
    c0 = math.sqrt(2.0 * 1.3)
    w = 1e-5
    x0 = math.sqrt(2.0 * w / c0)
    assert T._f11_origin_root(r, w, x0, 1e-12, T.MAX_ITER) is None
    roots = T.solve_roots(r, np.array([w]), order=1)
    xr = _oracle_root(r, w, x0)
    assert abs(roots.x[0] - float(xr)) <= 2e-12 * float(xr)


def test_the_other_view_takes_them_in_double_precision_too(monkeypatch):
    """frequencies_at's view (Newton in w at fixed k a 0.05-0.25, below x_d, nu = 0.3):
    F(1,1) on the quotient, no mpmath, each w a root of the oracle to 2e-12 (its Newton
    step from it, in mpmath at 60 digits)."""
    import pochhammer._kview as kview

    calls = []
    real = kview._mp_w
    monkeypatch.setattr(kview, "_mp_w", lambda *a, **k: calls.append(a) or real(*a, **k))
    r = speed_ratio_squared(0.3)
    x = np.array([0.05, 0.1, 0.25])
    assert x[-1] < T._f11_start(r)[0][-1]
    q, mode, w, _, conv, _, _ = kview.frequencies_dimensionless(r, x, 2.0, order=1)
    assert conv.all() and not calls
    with mpmath.workdps(60):
        for i in np.flatnonzero(mode == 1):
            f = lambda t: det_mp(1, mpmath.mpf(x[q[i]]), t, r)  # noqa: E731
            wm = mpmath.mpf(w[i])
            assert abs(f(wm) / mpmath.diff(f, wm)) <= 2e-12 * w[i], (x[q[i]], w[i])
