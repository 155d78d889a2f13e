"""A pipe's L(0,n) roots that its table resolves only to worse than rtol, solved again on
mpmath's Bessel values at the exact A and B combined in double precision
(pochhammer._tracer.exact_values_det, _exact_values_root), against the independent Gazis
determinant of pipe_oracle (J0/Y0 and I0/K0 columns from mpmath's own Bessel functions)."""

import math

import mpmath
import numpy as np
import pipe_oracle as PL
import pytest
from oracles import r_of
from spies import count_mp_evaluations

import pochhammer as ph
import pochhammer._tracer as tracer
from pochhammer._pipe_longitudinal import mp_pipe_determinant
from pochhammer._tracer import solve_roots

RTOL = 1e-12


def _double_roots(monkeypatch, r, eta, w):
    """The double roots as the root queries leave them (no root solved again)."""
    with monkeypatch.context() as mp:
        mp.setattr(tracer, "root_noise", lambda x, *a: np.zeros(len(x)))
        return solve_roots(r, np.asarray(w, dtype=float), eta=eta, strict=False)


@pytest.mark.parametrize("nu, eta, x_near, w", [
    (0.3, 0.5, 1.46, 18.87943943943944),  # W5's pair next to L(0,6)'s minimum
    (0.3, 0.5, 0.33, 2.3711811811811807),  # just above L(0,2)'s cutoff
    (-0.7, 0.2, 10.1, 10.0),  # L(0,1) below c_s: A < 0 beyond the switch, (I0, K0) scaled
    (0.0, 0.6, 1.0, 3.3),  # the nu = 0 form (divided by A)
])
def test_its_newton_ratio_is_the_mpmath_determinants_to_its_bound(nu, eta, x_near, w):
    """At a root, D / D_x of exact_values_det against that of the 40-digit mpmath
    determinant (the same equation's combine in mpmath): they differ by at most the bound
    times x, and the slopes -D_x / D_w agree."""
    r = r_of(nu)
    roots = solve_roots(r, np.array([w]), eta=eta)
    x = roots.x[np.abs(roots.x - w * math.sqrt(r)) > 1e-9 * w]  # (not nu = 0's plane wave)
    x = float(x[np.argmin(np.abs(x - x_near))])
    form = tracer._form(r, 0, eta)
    D, Dx, Dw, bound = tracer.exact_values_det(x, w, r, eta, form)
    assert math.isfinite(bound) and bound < 1e-10
    ctx = mpmath.MPContext()
    ctx.dps = 40
    Dm, Dxm, Dwm = mp_pipe_determinant(x, w, r, eta, ctx, form == tracer.K.FORM_PIPE_L_NU0)
    assert abs(D / Dx - float(Dm / Dxm)) <= bound * x, (x, D / Dx, float(Dm / Dxm), bound)
    assert math.isclose(-Dx / Dw, float(-Dxm / Dwm), rel_tol=1e-11)


def test_w5_polishes_no_root_in_mpmath_and_its_rescued_roots_are_the_oracles(monkeypatch):
    """The benchmark's W5 (nu 0.3, eta 0.5, 1000 frequencies to w = 20): the three roots its
    table resolves only to 1.7-5e-12 (one just above L(0,2)'s cutoff, the two of L(0,6)
    either side of its minimum) went to the mpmath polish until 2026-12-25; they are now
    resolved here, and equal the oracle's to rtol."""
    r, eta = r_of(0.3), 0.5
    w = np.linspace(0.01, 20.0, 1000)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    served = []
    real = tracer._exact_values_root

    def spy(*a):
        out = real(*a)
        if out is not None:
            served.append((out[0], a[5]))
        return out

    monkeypatch.setattr(tracer, "_exact_values_root", spy)
    roots = solve_roots(r, w, rtol=RTOL, eta=eta)
    assert roots.converged.all()
    assert not calls, calls
    assert len(served) >= 3, served
    wq = w[roots.query]
    for x, wv in served:
        (i,) = np.flatnonzero((roots.x == x) & (wq == wv))
        ref = PL.mp_root_checked(x, wv, r, eta)
        assert ref is not None and abs(x - ref) <= RTOL * ref, (x, wv, ref)


@pytest.mark.slow
@pytest.mark.parametrize("nu, eta", [(-0.7, 0.2), (-0.2, 0.45), (0.15, 0.7), (0.4, 0.9), (0.3, 0.5)])
def test_the_bound_is_three_times_the_error_after_its_step(monkeypatch, nu, eta):
    """EXACT_VALUES_AB_ULPS's calibration, on pipes apart from it: of the double roots just
    above the first three cutoffs (f / f_c - 1 = 1e-8 to 1e-2) and at 40 random
    frequencies to w = 40 whose table bound exceeds 3e-14, MAX_CHECKED at random: one
    Newton step on exact_values_det (both fields' values from mpmath, or one field's)
    lands within a third of that evaluation's bound of the oracle's root, and every root
    _exact_values_root accepts meets rtol."""
    r = r_of(nu)
    pipe = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)
    rng = np.random.default_rng(1225)
    w = [wc * (1 + d) for wc in ph.cutoff_frequencies(pipe, 3, family="longitudinal") * 2 * math.pi
         for d in (1e-8, 1e-6, 1e-4, 1e-3, 1e-2)]
    w = np.sort(np.concatenate([w, rng.uniform(0.05, 40.0, 40)]))
    roots = _double_roots(monkeypatch, r, eta, w)
    form = tracer._form(r, 0, eta)
    tab = tracer._table(r, eta, 0, w.max() + 3.0)
    wq = w[roots.query]
    noise = tracer.root_noise(roots.x, wq, r, form, tab)
    pick = np.flatnonzero((noise > 3e-14) & (roots.x > 0))
    pick = rng.choice(pick, min(MAX_CHECKED, pick.size), replace=False)
    tested = accepted = 0
    for i in pick:
        x0, w0 = float(roots.x[i]), float(wq[i])
        try:  # (one precision: x0 is within 1e-9 of the root it is compared with)
            ref = PL.mp_root_near(x0, w0, r, eta, dps=40)
        except ValueError:
            continue
        for exact in ((True, True), (False, True), (True, False)):  # both fields, or one
            D, Dx, Dw, bound = tracer.exact_values_det(x0, w0, r, eta, form, tab, exact)
            err = abs(x0 - D / Dx - ref) / ref
            assert err <= bound / 3.0, (nu, eta, x0, w0, exact, err, bound)
        tested += 1
        curv = tracer.newton_curvature(x0, w0, r, form, tab) if noise[i] <= tracer.ONE_STEP_NOISE else None
        got = tracer._exact_values_root(r, eta, form, tab, x0, w0, float(noise[i]), RTOL, curv)
        if got is not None:
            assert abs(got[0] - ref) <= RTOL * ref, (nu, eta, x0, w0, got, ref)
            accepted += 1
    assert tested >= MAX_CHECKED // 2 and accepted >= 2, (tested, accepted)


#: Roots each case of the calibration check compares with the oracle (1-2 s each).
MAX_CHECKED = 12
