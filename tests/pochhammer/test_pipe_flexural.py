"""F(m,n) of a pipe against references that share no code with the tracer: Gazis's 6x6
written out again from the displacement fields (pipe_flex_oracle: J_m/Y_m and I_m/K_m
columns, SciPy scan and mpmath roots), the Chebyshev-collocation eigen solver (counts),
the k = 0 factors in mpmath, Euler-Bernoulli bending of the hollow section, and reference
cutoffs and zero-group-velocity points computed apart (nu 0.3, eta 0.5 and 0.8)."""

import math

import mpmath
import numpy as np
import pytest
from fixed_k_counts import tracer_and_collocation
from oracles import ab_partials_over_dx, r_of
from pipe_flex_oracle import (gazis_det, mp_gazis_det, mp_k0_factors, mp_root_near, mp_root_near_w,
                              scan_roots)

import pochhammer as ph
from pochhammer._kview import frequencies_dimensionless, zgv_dimensionless
from pochhammer._pipe_flexural import pipe_f_det, pipe_f_table
from pochhammer._tracer import TracerError, solve_roots

W = np.array([0.4, 2.5, 7.0, 13.0])


def _x_max(w, eta):
    # room for a thin wall's plate-like bending branch (A0: w ~ (1 - eta) x^2)
    return max(1.6 * w + 2.0, 2.0 * math.sqrt(4.0 * w / (1.0 - eta)) + 2.0)


def _check_against_scan(nu, eta, m, w=W):
    r = r_of(nu)
    roots = solve_roots(r, w, order=m, eta=eta)
    assert roots.converged.all()
    for i, wi in enumerate(w):
        got = np.sort(roots.x[roots.query == i])
        ref = scan_roots(m, wi, r, eta, _x_max(wi, eta), points=4000)
        assert got.size == ref.size, (wi, got, ref)
        # the oracle's double scan of a thin wall is itself good to ~1e-10 only (the
        # mpmath test below holds the tracer to 1e-11)
        assert np.allclose(got, ref, rtol=1e-9), (wi, got, ref)


@pytest.mark.parametrize("nu,eta,m", [(0.3, 0.5, 1), (0.3, 0.1, 3), (-0.9, 0.5, 2), (0.49, 0.8, 1),
                                      (0.0, 0.95, 2), (0.3, 0.95, 5), (-0.9, 0.8, 1), (-0.9, 0.9, 1)])
def test_every_root_is_a_root_of_gazis_determinant(nu, eta, m):
    """Same count and the same roots (1e-9) as a scan of the independent 6x6 in each
    interval between its lines A = 0 and B = 0."""
    _check_against_scan(nu, eta, m)


@pytest.mark.slow
@pytest.mark.parametrize("nu", [-0.9, 0.0, 0.49])
@pytest.mark.parametrize("eta", [0.1, 0.8, 0.95])
@pytest.mark.parametrize("m", [1, 2, 10])
def test_every_root_on_the_whole_grid(nu, eta, m):
    """The grid's corners (the fast test above holds nu 0.3, eta 0.5 and m 3, 5)."""
    _check_against_scan(nu, eta, m)


@pytest.mark.parametrize("nu,eta,m", [(0.3, 0.97, 1), (-0.9, 0.95, 2), (0.49, 0.9, 3), (0.3, 0.1, 10)])
def test_roots_equal_the_mpmath_roots_of_gazis_determinant(nu, eta, m):
    """Each root at three frequencies against the oracle's 40-digit root next to it:
    rtol 1e-11 (roots the double determinant cannot resolve are polished in mpmath)."""
    r = r_of(nu)
    roots = solve_roots(r, np.array([1.1, 4.3, 9.7]), order=m, eta=eta)
    assert roots.converged.all()
    for x, w in zip(roots.x, roots.w):
        assert abs(mp_root_near(m, x, w, r, eta) - x) <= 1e-11 * x, (x, w)


@pytest.mark.parametrize("nu,eta,m,w", [(-0.0083, 0.4166, 5, 8.2071122), (0.3, 0.5, 10, 11.656641604010025),
                                         (-0.5, 0.6, 6, 5.095238095238095), (0.45, 0.5, 10, 12.208020050125313),
                                         (0.3, 0.5, 5, 10.5)])
def test_roots_with_a_field_just_beyond_the_central_piece_meet_rtol(nu, eta, m, w):
    """Every root at w where an F(m,1) or F(m,2) root has sqrt(A) or sqrt(B) in 2-2.3,
    just beyond the entire pair's piece, where J_m(s rho) / M_m(s) grows as s^(2m)
    across its Chebyshev piece: the oracle's 40-digit roots to 1e-12 (the default rtol).
    (They were 4e-12 to 3e-11 off, and not flagged, when that piece was fitted as it
    stands: a fit is good to eps of its largest value.)"""
    r = r_of(nu)
    roots = solve_roots(r, np.array([w]), order=m, eta=eta)
    assert roots.converged.all()
    for x in roots.x:
        assert abs(mp_root_near(m, x, w, r, eta) - x) <= 1e-12 * x, x


def test_the_resolution_bound_stays_above_the_actual_error():
    """The bound that decides which roots go to mpmath (pipe_f_root_noise, VALUE_ULPS)
    is at least 3x the actual error of the double root, thin walls included."""
    from scipy.optimize import brentq

    from pochhammer._pipe_flexural import pipe_f_root_noise

    worst = math.inf
    for nu, eta, m in [(0.3, 0.95, 2), (-0.9, 0.95, 1), (0.3, 0.99, 1), (0.3, 0.9, 3)]:
        r = r_of(nu)
        tab = pipe_f_table(eta, m, 40.0)
        for w in (0.3, 2.5):
            xs = np.linspace(1e-3, _x_max(w, eta), 3001)
            d = np.array([pipe_f_det(x, w, r, tab)[0] for x in xs])
            for j in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[:3]:
                xd = brentq(lambda x: pipe_f_det(x, w, r, tab)[0], xs[j], xs[j + 1], xtol=1e-16,
                            rtol=8.9e-16)
                err = abs(xd - mp_root_near(m, xd, w, r, eta)) / xd
                if err > 1e-14:
                    bound = pipe_f_root_noise(np.array([xd]), np.array([w]), r, tab)[0]
                    worst = min(worst, bound / err)
    assert worst >= 3.0, worst


@pytest.mark.parametrize("nu,eta,m", [(0.3, 0.5, 1), (-0.5, 0.1, 2), (0.3, 0.9, 1), (0.3, 0.8, 4)])
def test_counts_at_fixed_k_equal_the_collocation_solver(nu, eta, m):
    for xi, got, ref in tracer_and_collocation(r_of(nu), eta, m):
        assert got.size == ref.size, (xi, got, ref)
        # the collocation's own error (its eigenvalues w^2 carry an absolute error that
        # grows for thin walls at small w); this test is about the counts
        assert np.allclose(got ** 2, ref ** 2, rtol=1e-7, atol=1e-5)


@pytest.mark.parametrize("eta,m", [(0.5, 1), (0.99, 2), (0.1, 10)])
def test_cutoffs_are_the_zeros_of_the_k0_factors_in_mpmath(eta, m):
    """Each cutoff is a sign change of its k = 0 factor in mpmath (the thin ring's lowest,
    near 0.013 at eta 0.99, m = 2, included), and a coarser mpmath scan of both factors
    finds no other zero below the third."""
    r = r_of(0.3)
    pipe = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0,
                               c_p=1.0 / math.sqrt(r), c_s=1.0)
    f, why = ph.cutoff_frequencies(pipe, 4, family="flexural", order=m, with_factors=True)
    w = 2 * math.pi * f  # c_s = b = 1
    assert np.all(np.diff(w) > 0)
    for wi, name in zip(w, why):
        j = {"axial shear": 0, "plane strain": 1}[name]
        lo = mp_k0_factors(m, wi * (1 - 1e-9), r, eta, dps=60)[j]
        hi = mp_k0_factors(m, wi * (1 + 1e-9), r, eta, dps=60)[j]
        assert lo * hi < 0, (wi, name)
    grid = np.concatenate([np.geomspace(2e-3, 0.2 * w[0], 6), np.linspace(0.2 * w[0], w[2] * (1 - 1e-6), 60)])
    for j, factor in enumerate(("axial shear", "plane strain")):
        v = [mp_k0_factors(m, g, r, eta, dps=60)[j] for g in grid]
        n = sum(1 for a, b in zip(v[:-1], v[1:]) if a * b < 0)
        assert n == sum(1 for name in why[:2] if name == factor), (factor, n, why)
    # every branch starts at a cutoff (F(1,1) at the origin); a thin ring's third cutoff is
    # its thickness resonance (314 at eta 0.99), too far to trace: those below 20
    low = w[w < 20.0]
    assert low.size >= 2
    roots = solve_roots(r, np.array([low[-1] * 1.0001]), order=m, eta=eta)
    start = roots.cutoffs[1:] if m == 1 else roots.cutoffs
    assert np.allclose(start[:low.size], low, rtol=1e-14)


def test_reference_cutoffs_and_zgv_points():
    """Reference values computed apart (nu 0.3): F(1,n) cutoffs of eta 0.5 and 0.8 (the
    two near-coincident ones at eta 0.8, 15.7777 and 15.9965, separated) and the ZGV
    points of F(1,6) and F(1,9) at eta 0.5, which are double roots of the oracle."""
    r = r_of(0.3)
    for eta, ref in ((0.5, [1.3547, 2.9438, 6.5649, 7.4726, 11.5509, 12.7064]),
                     (0.8, [1.1134, 2.6372, 15.7777, 15.9965])):
        pipe = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0,
                                   c_p=1.0 / math.sqrt(r), c_s=1.0)
        w = 2 * math.pi * ph.cutoff_frequencies(pipe, len(ref), family="flexural", order=1)
        assert np.allclose(w, ref, atol=6e-5), (eta, w)
    pts = zgv_dimensionless(r, 20.0, order=1, eta=0.5)
    assert [p[0] for p in pts] == [6, 9]
    assert np.allclose([p[1:] for p in pts], [(3.169, 11.0716), (2.240, 18.906)], atol=6e-4)
    for _, x, w in pts:
        with mpmath.workdps(40):
            d = mpmath.diff(lambda v: mp_gazis_det(1, v, w, r, 0.5), x)
            scale = abs(mp_gazis_det(1, x * 1.01, w, r, 0.5)) / (0.01 * x)
        assert abs(d) <= 1e-8 * scale
        assert abs(mp_gazis_det(1, x, w, r, 0.5)) <= 1e-12 * scale * x


@pytest.mark.parametrize("eta", [0.3, 0.8, 0.97, 0.99])
def test_euler_bernoulli_limit_of_the_hollow_section(eta):
    """F(1,1) as k -> 0: w = (c_0/c_s) r_g x^2 with r_g^2 = (1 + eta^2) / 4, the radius of
    gyration of the hollow section; the relative remainder falls as x^2."""
    nu = 0.3
    r = r_of(nu)
    c0 = math.sqrt(2 * (1 + nu))
    rg = math.sqrt(1 + eta * eta) / 2
    x = np.array([0.004, 0.008, 0.016])
    q, mode, w, _, conv, _, _ = frequencies_dimensionless(r, x, 1.0, order=1, eta=eta)
    w1 = w[mode == 1]
    assert conv.all() and w1.size == 3
    rem = w1 / (c0 * rg * x * x) - 1
    assert np.all(rem < 0) and np.all(np.abs(rem) < 1e-3)
    assert abs(rem[2] / rem[1] - 4) < 0.05 and abs(rem[1] / rem[0] - 4) < 0.05, rem


@pytest.mark.parametrize("w", [1.9588073428017308e-07, 1.9588073428017305e-11])
def test_f11_where_the_double_6x6_has_no_resolution_estimate(w):
    """Far below the kb where the double 6x6 is trusted its partial D_w can round to
    exactly zero at the start point, so that its resolution bound is infinite (these two
    frequencies: a steel pipe, 5/10 mm, at 0.01 and 1e-6 Hz). The root is still found
    in mpmath (it raised OverflowError), and it is Euler-Bernoulli's bending of the
    hollow section to O(x^2)."""
    from pochhammer import _tracer as T

    r, eta = r_of(0.3), 0.5
    px, pw, _ = T._f11_start(r, eta)
    x0 = float(np.interp(math.sqrt(w), np.sqrt(pw), px))
    assert not np.isfinite(T._f11_noise(r, np.array([x0]), np.array([w]), eta)[0])  # the case
    roots = solve_roots(r, np.array([w]), order=1, eta=eta)
    assert roots.converged.all() and roots.x.size == 1
    c0 = math.sqrt(2 * (1 + 0.3))
    rg = math.sqrt(1 + eta * eta) / 2
    x_eb = math.sqrt(w / (c0 * rg))
    rem = roots.x[0] / x_eb - 1
    assert 0 < rem < 2 * x_eb * x_eb, rem  # w falls below w_EB as x^2, so x lies above x_EB
    assert abs(roots.slope[0] / (2 * c0 * rg * roots.x[0]) - 1) < 4 * x_eb * x_eb


def test_group_velocity_is_the_slope_of_the_oracle_roots():
    r, eta, m = r_of(0.3), 0.5, 2
    roots = solve_roots(r, np.array([6.0]), order=m, eta=eta)
    h = 1e-5
    for x, s in zip(roots.x, roots.slope):
        lo = mp_root_near(m, x, 6.0 - h, r, eta)
        hi = mp_root_near(m, x, 6.0 + h, r, eta)
        fd = 2 * h / (hi - lo)
        assert abs(fd - s) <= 1e-6 * abs(s), (x, s, fd)


def test_no_spurious_root_on_the_shear_line():
    """Gazis's plain 6x6 has a double zero on c_phase = c_s (B = 0); the tracer's form does
    not: it is finite, continuous through B = 0 and has no zero there, where the oracle's
    double-precision scan (open intervals) has none either."""
    r, eta, m = r_of(0.3), 0.5, 1
    tab = pipe_f_table(eta, m, 20.0)
    for w in (3.0, 7.0, 11.0):
        d = [pipe_f_det(w * (1 + e), w, r, tab)[0] for e in (-1e-8, 0.0, 1e-8)]
        assert d[1] != 0 and np.sign(d[0]) == np.sign(d[1]) == np.sign(d[2])
        # smooth: the second difference over 1e-8 is at the rounding level
        assert abs(d[0] - 2 * d[1] + d[2]) <= 1e-9 * abs(d[1])
        plain = [gazis_det(m, w * (1 + e), w, r, eta) for e in (-1e-3, -1e-4)]
        assert abs(plain[1]) < 0.05 * abs(plain[0])  # the oracle's B^2: 100x smaller


def test_f11_the_double_determinant_cannot_resolve_is_refused(monkeypatch):
    """Where neither Gazis's double 6x6 nor the wall's transfer matrix resolves F(1,1)
    within the mpmath start's range, the trace is refused, naming the cause (not a wrong
    curve). No pipe of the accepted range is refused now (nu = -0.9 at eta 0.8 needs the
    start to k b = 3.4 on the 6x6; at eta 0.9 the 6x6 never resolves it and F(1,n) goes to
    the transfer matrix: both checked above): the range is cut to k b = 0.01 to reach the
    refusal; at 1 the transfer matrix takes over."""
    import pochhammer._tracer as tracer

    def fresh():  # the nodes and the choice of determinant are remembered per (r, eta)
        tracer._f11_nodes.cache_clear()
        tracer._thin_wall.cache_clear()

    r = r_of(-0.9)
    try:
        monkeypatch.setattr(tracer, "F11_X_MAX_PIPE", 1.0)
        fresh()
        assert tracer._thin_wall(r, 1, 0.8)  # the 6x6 is not resolved by k b = 1
        assert solve_roots(r, np.array([2.0]), order=1, eta=0.8).converged.all()
        monkeypatch.setattr(tracer, "F11_X_MAX_PIPE", 0.01)
        fresh()
        with pytest.raises(TracerError, match=r"too noisy up to k a = 0.01"):
            solve_roots(r, np.array([2.0]), order=1, eta=0.8)
    finally:
        monkeypatch.undo()
        fresh()


def test_roots_the_6x6_cannot_resolve_are_solved_on_the_transfer_matrix(monkeypatch):
    """F(1,1) of a thick wall (eta 0.5) at k b 0.5-1.2: Gazis's 6x6 resolves it only to
    1e-10-1e-12, worse than rtol; the transfer matrix resolves most of these roots in
    double precision (before mpmath, which took 25 ms each), and every root equals the
    oracle's mpmath root. (The 6x6 over w^4 takes these roots first and needs no rescue,
    test_pipe_f11_origin; it is switched off here, as where it declines.)"""
    import pochhammer._tracer as tracer

    monkeypatch.setattr(tracer, "_f11_origin_root", lambda *a, **k: None)
    rescued, polished = [], []
    real_rescue, real_polish = tracer._thin_rescue, tracer._mp_polish
    monkeypatch.setattr(tracer, "_thin_rescue",
                        lambda *a: rescued.append(a) or real_rescue(*a))
    monkeypatch.setattr(tracer, "_mp_polish", lambda *a, **k: polished.append(a) or real_polish(*a, **k))
    r = r_of(0.3)
    roots = solve_roots(r, np.linspace(0.2, 0.75, 12), order=1, eta=0.5)
    assert roots.converged.all()
    assert len(rescued) >= 10  # the 6x6 left them unresolved
    assert len(polished) <= len(rescued) - 6  # most needed no mpmath
    for x, w in zip(roots.x, roots.w):
        assert abs(mp_root_near(1, x, w, r, 0.5, dps=40) - x) <= 1e-11 * x, (x, w)



def _oracle_slope(m, x, w, ratio, eta, dps=60, h=1e-12):
    """dw/dx = -D_x / D_w of the oracle's determinant at (x, w), by central differences
    over h at ``dps`` digits (error h^2)."""
    with mpmath.workdps(dps):
        x, w, h = mpmath.mpf(x), mpmath.mpf(w), mpmath.mpf(h)
        dx = mp_gazis_det(m, x + h, w, ratio, eta, dps) - mp_gazis_det(m, x - h, w, ratio, eta, dps)
        dw = mp_gazis_det(m, x, w + h, ratio, eta, dps) - mp_gazis_det(m, x, w - h, ratio, eta, dps)
        return float(-dx / dw)


def test_roots_just_short_of_rtol_take_one_mpmath_step(monkeypatch):
    """Four F(1,n) roots of W6's grid (nu 0.3, eta 0.5) whose 6x6 bound is 1.5e-12 to
    1.1e-11, just above rtol 1e-12: one Newton step in mpmath from the double root,
    certified by its quadratic convergence, gives the oracle's 40-digit root to 1e-14 and
    the slope of its curve to 2e-14, on one mpmath evaluation per root. (The slope is
    carried from the double root to the polished one: left where it was evaluated, it
    is off by up to 2e-13 here.)"""
    import pochhammer._tracer as tracer
    from spies import count_mp_evaluations

    polished = count_mp_evaluations(monkeypatch, tracer, "_mp_polish")
    r, eta = r_of(0.3), 0.5
    w = np.linspace(0.01, 20.0, 1000)[[373, 945, 946, 952]]
    roots = solve_roots(r, w, order=1, eta=eta)
    assert roots.converged.all()
    assert len(polished) >= 4  # the bound still sends them to mpmath
    assert [n for _, n in polished] == [1] * len(polished)
    for a, _ in polished:
        x0, wi = float(a[0]), float(a[1])
        i = int(np.argmin(np.abs(roots.x - x0) + np.abs(roots.w - wi)))
        x, s = roots.x[i], roots.slope[i]
        ref = mp_root_near(1, x, wi, r, eta)
        assert abs(ref - x) <= 1e-14 * x, (x, wi, ref)
        ref_slope = _oracle_slope(1, ref, wi, r, eta)
        assert abs(ref_slope - s) <= 2e-14 * abs(ref_slope), (x, wi, s, ref_slope)


def test_the_other_view_solves_them_on_the_transfer_matrix_too(monkeypatch):
    """The same at fixed k (frequencies_at's view, Newton in w): the F(1,1) roots the
    6x6 leaves unresolved at k b 0.5-1.2 are resolved on the transfer matrix, equal to the
    oracle's mpmath roots. (As above, the 6x6 over w^4 would take them first: off here.)"""
    import pochhammer._kview as kview

    monkeypatch.setattr(kview, "_f11_origin_root_w", lambda *a, **k: None)
    rescued = []
    real = kview._thin_rescue
    monkeypatch.setattr(kview, "_thin_rescue",
                        lambda *a, **k: (lambda g: rescued.append(g is not None) or g)(real(*a, **k)))
    r = r_of(0.3)
    x = np.linspace(0.5, 1.2, 8)
    q, mode, w, _, conv, _, _ = frequencies_dimensionless(r, x, 4.0, order=1, eta=0.5)
    assert conv.all()
    assert sum(rescued) >= 4, rescued
    for i in np.flatnonzero(mode == 1):
        assert abs(mp_root_near_w(1, x[q[i]], w[i], r, 0.5, dps=40) - w[i]) <= 1e-11 * w[i]


def test_pipe_flexural_through_the_public_api(tmp_path):
    pipe = ph.Pipe(inner_radius=0.025, outer_radius=0.05, density=7850.0, youngs_modulus=210e9,
                   poisson_ratio=0.3)
    f = np.linspace(0.0, 60e3, 61)
    c = ph.dispersion(pipe, f, family="flexural", order=1)
    assert c.family == "flexural" and c.order == 1 and c.branches[0].label == "F(1,1)"
    n = len(c.branches) - 1
    assert n >= 2
    fc, why = ph.cutoff_frequencies(pipe, n, family="flexural", order=1, with_factors=True)
    assert np.allclose([b.cutoff_hz for b in c.branches[1:]], fc, rtol=1e-12)
    m = ph.modes_at(pipe, 40e3, family="flexural", order=2, precision="mpmath")
    m2 = ph.modes_at(pipe, 40e3, family="flexural", order=2)
    assert "F(2,1)" in m.label and np.allclose(m.wavenumber, m2.wavenumber, rtol=1e-12)
    k = ph.frequencies_at(pipe, [10.0, 50.0], fmax=60e3, family="flexural", order=1)
    assert k.branches[0].label == "F(1,1)"
    from pochhammer.cli import main

    out = tmp_path / "c.csv"
    assert main(["curves", "--inner-radius", "0.025", "--radius", "0.05", "--family", "flexural",
                 "--order", "2", "--fmax", "60e3", "--points", "16", "--csv", str(out)]) == 0
    assert "F(2,1)" in out.read_text()


def test_the_compiled_expansion_is_the_plain_one():
    """laplace6_compiled (shared 2x2 minors) against laplace6 (each 3x3 minor on its own)
    on random columns spanning six decades: D bit for bit, D_x and D_w (and the noise
    bound) to rounding: within 1e-11 of their size plus the bound of D's terms."""
    from pochhammer._pipe_flexural import laplace6, laplace6_compiled

    rng = np.random.default_rng(7)
    for _ in range(300):
        cols = tuple(tuple(tuple(float(v) for v in rng.normal(size=6) * 10 ** rng.uniform(-3, 3, size=6))
                           for _ in range(3)) for _ in range(6))
        for noise in (False, True):
            a, b = laplace6(cols, noise), laplace6_compiled(cols, 1.0 if noise else 0.0)
            assert a[0] == b[0]
            scale = laplace6(cols, True)[2]  # the permanent-type bound of D's terms
            assert abs(a[1] - b[1]) <= 1e-11 * (abs(a[1]) + scale)
            assert abs(a[2] - b[2]) <= 1e-11 * (abs(a[2]) + scale)


def test_a_root_without_a_finite_resolution_bound_is_polished_with_a_bounded_move():
    """A root whose double bound is infinite (a partial rounded to zero) gets every digit
    double has on top of the rescue's, and may not move farther than the floor: an
    unbounded move could land on another branch's root and be taken as this one."""
    from pochhammer._tracer import MPMATH_MAX_SHIFT, NOISY_SHIFT_FACTOR, RESCUE_DPS, noisy_dps, noisy_shift

    assert noisy_dps(math.inf) == noisy_dps(1.0) == RESCUE_DPS + 16
    assert noisy_dps(math.nan) == RESCUE_DPS + 16
    assert noisy_dps(1e-13) == RESCUE_DPS + 3
    assert noisy_shift(math.inf) == noisy_shift(math.nan) == MPMATH_MAX_SHIFT
    assert noisy_shift(math.inf, 1e-12) == 1e-12
    assert noisy_shift(1e-5) == NOISY_SHIFT_FACTOR * 1e-5


@pytest.mark.parametrize("m, nu, eta", [(1, 0.3, 0.5), (2, -0.7, 0.2), (5, 0.45, 0.6)])
def test_the_partials_in_a_and_b_are_the_mpmath_determinants_differences(m, nu, eta):
    """combine_pipe_f_ab's analytic D_A and D_B (the resolution bound's A-and-B term)
    against central differences of the mpmath 6x6 at 40 digits, in r at fixed x and w (A
    alone moves) and in w at fixed x and r w^2 (B alone), as D_A / D_x and D_B / D_x at
    the tracer's roots (where the table's and mpmath's scales drop out), on the entire
    pair and on the Bessel pairs; and its D, D_x and entries' bound are combine_pipe_f's."""
    from pochhammer._pipe_flexural import (_HEADER, combine_pipe_f, combine_pipe_f_ab, mp_pipe_f_determinant,
                                           pipe_f_values)

    r = r_of(nu)
    w = np.array([0.9, 3.3, 9.1, 17.5])
    roots = solve_roots(r, w, eta=eta, order=m)
    tab = pipe_f_table(eta, m, 30.0)
    a = tab[0, _HEADER, 0, 0]
    checked, modes = 0, set()
    for x, wq in zip(roots.x, roots.w):
        if x <= 0.0:
            continue
        X = x * x
        mA, vA = pipe_f_values(r * wq * wq - X, tab)
        mB, vB = pipe_f_values(wq * wq - X, tab)
        D, Dx, N, D_A, D_B = combine_pipe_f_ab(x, wq, r, float(m), a, mA, vA, mB, vB)
        assert (D, Dx, N) == tuple(combine_pipe_f(x, wq, r, float(m), a, mA, vA, mB, vB, True))
        fa, fb = ab_partials_over_dx(lambda xx, ww, rr, ctx: mp_pipe_f_determinant(xx, ww, rr, eta, m, ctx), x, wq, r)
        scale = abs(r * wq * wq * D_A / Dx) + abs(wq * wq * D_B / Dx)
        assert abs(D_A / Dx - fa) * abs(r * wq * wq) <= 1e-9 * scale, (x, wq)
        assert abs(D_B / Dx - fb) * wq * wq <= 1e-9 * scale, (x, wq)
        checked += 1
        modes.add((mA, mB))
    assert checked >= 8 and len(modes) >= 3, (checked, modes)
