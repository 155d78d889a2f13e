"""A pipe's L(0,n) roots next to a cutoff, resolved on the k = 0 value plus X times the
mean slope (pochhammer._pipe_cutoff_local), against the independent Gazis determinant of
pipe_oracle (J0/Y0 and I0/K0 columns from mpmath's own Bessel functions)."""

import math

import numpy as np
import pipe_oracle as PL
import pytest
from oracles import r_of
from spies import count_mp_evaluations

import pochhammer as ph
import pochhammer._tracer as tracer
from pochhammer import _pipe_cutoff_local as P
from pochhammer._pipe_longitudinal import mp_pipe_determinant
from pochhammer._tracer import solve_roots

RTOL = 1e-12


def _pipe(r, eta):
    return ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0, c_p=1.0 / math.sqrt(r), c_s=1.0)


def _cutoffs(r, eta, count):
    return ph.cutoff_frequencies(_pipe(r, eta), count, family="longitudinal") * 2 * math.pi


def test_k0_value_is_the_4x4_at_k_0():
    """w^4 q1 R (the two factors in mpmath) is the 4x4 at x = 0, and each factor vanishes
    at the cutoffs of its family (where the independent oracle's k = 0 determinant does)."""
    from pochhammer._tracer import _mp_context

    ctx = _mp_context(40)
    for nu, eta, w in ((0.3, 0.5, 7.3), (-0.5, 0.2, 3.1), (0.45, 0.9, 40.2)):
        r = r_of(nu)
        q, R = P.k0_factors_mp(w, r, eta)
        D = float(mp_pipe_determinant(0, w, r, eta, ctx)[0])
        assert abs(w ** 4 * q * R - D) <= 1e-14 * abs(D)
    r, eta = r_of(0.3), 0.5
    for w0 in _cutoffs(r, eta, 6):
        lo, hi = w0 * (1 - 1e-9), w0 * (1 + 1e-9)
        q_lo, R_lo = P.k0_factors_mp(lo, r, eta)
        q_hi, R_hi = P.k0_factors_mp(hi, r, eta)
        assert (q_lo * q_hi < 0) != (R_lo * R_hi < 0), w0  # exactly one factor changes sign
        d_lo, d_hi = (float(PL.mp_gazis_det(0.0, v, r, eta, dps=40)) for v in (lo, hi))
        assert d_lo * d_hi < 0, w0


@pytest.mark.parametrize("nu, eta", [(0.3, 0.5), (-0.5, 0.3), (0.45, 0.8), (-0.9, 0.2)])
def test_roots_next_to_cutoffs_meet_rtol_partly_without_mpmath(monkeypatch, nu, eta):
    r = r_of(nu)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    tested = 0
    for wc in _cutoffs(r, eta, 8):
        if wc > 60.0:
            continue
        for d in (1e-9, 1e-6, 1e-3):
            w = wc * (1 + d)
            roots = solve_roots(r, np.array([w]), rtol=RTOL, eta=eta)
            i = int(np.argmin(roots.x))
            x = float(roots.x[i])
            if x > 0.05 * w:  # this cutoff's branch leaves k = 0 backwards
                continue
            assert roots.converged[i]
            ref = PL.mp_root_checked(x, w, r, eta)
            if ref is None:
                continue
            assert abs(x - ref) <= RTOL * ref, (nu, eta, wc, d, x, ref)
            tested += 1
    assert tested >= 9
    # at least a quarter of them resolved here (the bound on G is a sum of worst cases,
    # its median 150x the error: 27-73 % of these go to mpmath)
    near = [a for a, _ in calls if float(a[0]) <= 0.05 * float(a[1])]
    assert len(near) <= tested - tested // 4, near


def test_w5_leaves_its_roots_next_to_cutoffs_to_no_polish(monkeypatch):
    """The benchmark's W5 (nu = 0.3, eta = 0.5, 1000 frequencies to w = 20): the roots next to
    cutoffs (k b <= 0.05 w) are all resolved here (they went to mpmath before), and equal
    the oracle's."""
    r, eta = r_of(0.3), 0.5
    w = np.linspace(0.01, 20.0, 1000)
    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    roots = solve_roots(r, w, rtol=RTOL, eta=eta)
    assert roots.converged.all()
    wq = w[roots.query]
    assert all(float(a[0]) > 0.05 * float(a[1]) for a, _ in calls), calls
    cut = _cutoffs(r, eta, 10)
    near = [i for i in range(roots.x.size)
            if np.min(np.abs(wq[i] / cut - 1.0)) < 2e-3 and roots.x[i] < 0.05 * wq[i]]
    assert len(near) >= 3
    for i in near:
        ref = PL.mp_root_checked(float(roots.x[i]), float(wq[i]), r, eta)
        assert ref is not None and abs(roots.x[i] - ref) <= RTOL * ref, (wq[i], roots.x[i], ref)


@pytest.mark.slow
def test_bound_is_three_times_the_error():
    """PIPE_LOCAL_ULPS's calibration, on cases apart from it: nu from -0.9 to 0.49, eta from
    0.1 to 0.9, cutoffs below w = 80, w / w_c - 1 from +-1e-10 to 3e-2 (k b up to
    LOCAL_MAX_X_RATIO w); every error is at most a third of the bound."""
    rng = np.random.default_rng(2212)
    n = 0
    while n < 60:
        nu, eta = float(rng.uniform(-0.9, 0.49)), float(rng.uniform(0.1, 0.9))
        r = r_of(nu)
        cuts = _cutoffs(r, eta, 12)
        cuts = cuts[cuts < 80.0]
        if not cuts.size:
            continue
        wc = float(rng.choice(cuts))
        w = wc * (1 + 10 ** rng.uniform(-10, -1.5) * rng.choice([1, 1, 1, -1]))
        tab = tracer._table(r, eta, 0, 1.5 * w + 5.0)
        roots = solve_roots(r, np.array([w]), rtol=RTOL, eta=eta)
        for x0 in roots.x[(roots.x > 0) & (roots.x <= P.LOCAL_MAX_X_RATIO * w)]:
            start = float(x0) * (1 + 1e-10 * rng.standard_normal())
            x, _, _, bound, ok = P.local_pipe_root(r, eta, tab, start, w, RTOL, 30)
            ref = PL.mp_root_checked(float(x0), w, r, eta)
            if not ok or ref is None:
                continue
            err = abs(x - ref) / ref
            assert err <= bound / 3.0, (nu, eta, wc, w, x, err, bound)
            n += 1


def test_refuses_roots_beyond_its_calibrated_range_and_the_nu0_form():
    r, eta = r_of(0.3), 0.5
    w = 10.0
    roots = solve_roots(r, np.array([w]), rtol=RTOL, eta=eta)
    tab = tracer._table(r, eta, 0, 1.5 * w + 5.0)
    x0 = float(roots.x[np.argmax(roots.x)])
    assert x0 > P.LOCAL_MAX_X_RATIO * w
    *_, ok = P.local_pipe_root(r, eta, tab, x0, w, RTOL, 30)
    assert not ok
    # nu = 0 (r = 1/2) is traced on its own form (the plane wave divided out): not served
    # here, its noisy roots still converge (mpmath)
    wc = float(_cutoffs(0.5, eta, 3)[1])
    roots = solve_roots(0.5, np.array([wc * (1 + 1e-8)]), rtol=RTOL, eta=eta)
    assert roots.converged.all()
