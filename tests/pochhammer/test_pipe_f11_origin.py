"""F(1,1) of a pipe near the origin in double precision, from Gazis's 6x6 over w^4,
against the pipe oracle written apart (pipe_flex_oracle: Gazis's determinant as printed,
from mpmath's Bessel functions, tractions from the displacements, roots by mpmath)."""

import math

import numpy as np
import pytest
from oracles import r_of
from pipe_flex_oracle import mp_gazis_det, mp_root_near, mp_root_near_w

from pochhammer import _tracer as T
from pochhammer._kview import frequencies_dimensionless
from pochhammer._pipe_f11_origin import Z_MAX_PIPE, pipe_f11_det, pipe_f11_noise

#: (nu, eta) of pipes whose F(1,1) goes through Gazis's 6x6 (not the transfer matrix).
PIPES = ((0.3, 0.5), (-0.9, 0.5), (0.49, 0.1), (0.0, 0.3), (-0.5, 0.8), (0.3, 0.8))


def _oracle_dps(x):
    """Digits for the oracle at k b = x: its determinant falls as about x^12 from terms of
    order 1 (module notes of pochhammer._tracer), so those digits go to cancellation."""
    return 40 + int(12 * max(0.0, -math.log10(x)))


def _guess_w(r, eta, x):
    """F(1,1)'s w at x from the tracer's other view: only the oracle's starting point."""
    q, mode, w, _, conv, _, _ = frequencies_dimensionless(r, np.array([x]), 4.0, order=1, eta=eta)
    return float(w[mode == 1][0])


@pytest.mark.parametrize("nu,eta", PIPES)
def test_roots_of_the_quotient_are_the_oracles_f11_roots(nu, eta):
    """Newton on D~ at fixed w from 1 % off lands on the oracle's root to 2e-12, wherever
    the quotient's resolution bound is at most 1e-12 (else it declines). At nu = 0.3,
    eta = 0.5 that is from k b = 0.1 up (the plain 6x6 resolves 1e-5 at k b 0.1 and 1e-12
    only at 1.2); thinner walls lose digits to the rows of their two surfaces (eta 0.8:
    1e-12 from k b ~ 1)."""
    r = r_of(nu)
    used = 0
    for x_or in np.geomspace(0.05, 1.5, 7):
        w = mp_root_near_w(1, float(x_or), _guess_w(r, eta, x_or), r, eta, dps=_oracle_dps(x_or))
        xr = mp_root_near(1, float(x_or), w, r, eta, dps=_oracle_dps(x_or))
        got = T._f11_origin_root(r, w, 1.01 * xr, 1e-12, T.MAX_ITER, eta=eta)
        if got is None:
            assert pipe_f11_noise(xr, w, r, eta) > 1e-12 or max(abs(r * w * w - xr * xr), xr * xr) > Z_MAX_PIPE
            assert (nu, eta) != (0.3, 0.5) or x_or < 0.1, x_or
            continue
        used += 1
        assert abs(got[0] - xr) <= 2e-12 * xr, (nu, eta, xr, got[0])
    assert used >= (6 if (nu, eta) == (0.3, 0.5) else 1), (nu, eta, used)


@pytest.mark.parametrize("nu,eta", [(0.3, 0.5), (-0.9, 0.5), (0.49, 0.1)])
def test_slope_of_the_quotient_is_the_oracles_group_velocity(nu, eta):
    """dw/dx = -D~_x / D~_w at the root against a central difference of the oracle's
    roots (h = 1e-5 in w: its error h^2 w''' ~ 1e-10 relative)."""
    r = r_of(nu)
    x0 = 0.8
    w = mp_root_near_w(1, x0, _guess_w(r, eta, x0), r, eta, dps=_oracle_dps(x0))
    got = T._f11_origin_root(r, w, x0, 1e-12, T.MAX_ITER, eta=eta)
    assert got is not None
    h = 1e-5 * w
    lo = mp_root_near(1, x0, w - h, r, eta, dps=_oracle_dps(x0) + 10)
    hi = mp_root_near(1, x0, w + h, r, eta, dps=_oracle_dps(x0) + 10)
    assert abs(got[1] - 2 * h / (hi - lo)) <= 1e-8 * got[1]


def test_the_quotient_is_the_determinant_over_w4_and_has_no_factor_left():
    """D~ w^4 / mp(Gazis) keeps one sign (the tracer's columns and the oracle's differ by
    nonzero scalings only, and the oracle's B^2 has none), so D~ changes sign at the
    oracle's root alone; towards w = 0 it tends to a nonzero limit: no factor of w is
    left in it."""
    r, eta, x = r_of(0.3), 0.5, 0.4
    w_root = mp_root_near_w(1, x, 0.13, r, eta, dps=60)
    ws = w_root * np.array([0.9, 0.95, 1.05, 1.1])
    ratios = [pipe_f11_det(x, w, r, eta)[0] * w ** 4 / float(mp_gazis_det(1, x, w, r, eta, dps=60)) for w in ws]
    assert all(np.sign(q) == np.sign(ratios[0]) for q in ratios)
    d = [pipe_f11_det(x, w, r, eta)[0] for w in ws]
    assert np.sign(d[1]) != np.sign(d[2]) and np.sign(d[0]) == np.sign(d[1]) and np.sign(d[2]) == np.sign(d[3])
    tiny = [pipe_f11_det(x, w, r, eta)[0] for w in (1e-6, 1e-4, 1e-2)]
    assert abs(tiny[0] / tiny[2] - 1) < 0.05 and abs(tiny[1] / tiny[2] - 1) < 0.05


def test_the_resolution_bound_stays_above_the_actual_error():
    """At the roots Newton on D~ reaches in double precision (from the oracle's root, to
    a stall), the quotient's bound on the relative error in x is above the error made."""
    r, eta = r_of(0.3), 0.5
    for x_or, w0 in ((0.06, 0.0032), (0.12, 0.0125), (0.2, 0.033), (0.5, 0.2)):
        w = mp_root_near_w(1, x_or, w0, r, eta, dps=_oracle_dps(x_or))
        xr = mp_root_near(1, x_or, w, r, eta, dps=_oracle_dps(x_or))
        x = xr
        for _ in range(6):
            D, Dx, _ = pipe_f11_det(x, w, r, eta)
            x -= D / Dx
        assert abs(x - xr) / xr <= pipe_f11_noise(x, w, r, eta), (x_or, abs(x - xr) / xr)


def test_low_pipe_f11_roots_need_no_mpmath(monkeypatch):
    """W6's low frequencies (eta 0.5, w 0.01-0.75): every F(1,1) root in double precision,
    equal to the oracle's; no mpmath polish and no transfer-matrix rescue."""
    calls = []
    real = T._mp_polish
    monkeypatch.setattr(T, "_mp_polish", lambda *a, **k: calls.append(a) or real(*a, **k))
    r, eta = r_of(0.3), 0.5
    w = np.linspace(0.01, 0.75, 9)
    roots = T.solve_roots(r, w, order=1, eta=eta)
    assert roots.converged.all() and not calls
    for q, wq in enumerate(w):
        x = roots.x[(roots.query == q) & (roots.mode == 1)]
        assert x.size == 1
        xr = mp_root_near(1, float(x[0]), float(wq), r, eta, dps=_oracle_dps(float(x[0])))
        assert abs(x[0] - xr) <= 2e-12 * xr, (wq, x[0], xr)


def test_the_other_view_needs_no_mpmath_either(monkeypatch):
    """frequencies_at's view (Newton in w at fixed k b 0.2-1.2, eta 0.5): F(1,1) on the
    6x6 over w^4 where the plain 6x6 is too noisy, no mpmath, equal to the oracle's roots.
    (In w the bound is twice that in x, w ~ x^2: below k b ~ 0.15 mpmath still serves.)"""
    import pochhammer._kview as kview

    calls = []
    real = kview._mp_w
    monkeypatch.setattr(kview, "_mp_w", lambda *a, **k: calls.append(a) or real(*a, **k))
    r, eta = r_of(0.3), 0.5
    x = np.geomspace(0.2, 1.2, 6)
    q, mode, w, _, conv, res, _ = frequencies_dimensionless(r, x, 4.0, order=1, eta=eta)
    assert conv.all() and not calls
    for i in np.flatnonzero(mode == 1):
        xq = float(x[q[i]])
        wr = mp_root_near_w(1, xq, float(w[i]), r, eta, dps=_oracle_dps(xq))
        assert abs(w[i] - wr) <= 2e-12 * wr, (xq, w[i], wr)
