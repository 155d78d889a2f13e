"""L(0,n) of a pipe against references that share no code with the tracer: Gazis's
determinant written out again (pipe_oracle: J0/Y0 and I0/K0 columns, SciPy scan and mpmath
roots), the Chebyshev-collocation eigen solver (counts), Love's long-wave limit and the
k = 0 factors in mpmath."""

import math

import mpmath
import numpy as np
import pytest
from oracles import ab_partials_over_dx, r_of
from pipe_oracle import mp_gazis_det, mp_k0_radial_factor, mp_root_near, scan_roots

import pochhammer as ph
from pochhammer._kview import frequencies_dimensionless, zgv_dimensionless
from pochhammer._tracer import solve_roots
from pochhammer.bench.collocation import frequencies, wavenumbers


def _x_max(w, eta):
    # room for a thin wall's plate-like bending branch (A0: w ~ (1 - eta) x^2)
    return max(1.6 * w + 2.0, 2.0 * math.sqrt(4.0 * w / (1.0 - eta)) + 2.0)


@pytest.mark.parametrize("nu", [-0.9, 0.0, 0.3, 0.49])
@pytest.mark.parametrize("eta", [0.1, 0.5, 0.8, 0.95])
def test_every_root_is_a_root_of_gazis_determinant(nu, eta):
    """Same count and the same roots (1e-9) as a scan of the independent determinant in
    each interval between its lines A = 0 and B = 0 (nu = 0: the exact plane wave
    x = w sqrt(r) lies on such a line; it is checked in closed form)."""
    r = r_of(nu)
    w = np.array([0.4, 2.5, 7.0, 13.0])
    roots = solve_roots(r, w, eta=eta)
    assert roots.converged.all()
    for i, wi in enumerate(w):
        got = np.sort(roots.x[roots.query == i])
        if nu == 0.0:
            line = np.abs(got - wi * math.sqrt(0.5)) <= 1e-14 * wi
            assert line.sum() == 1
            got = got[~line]
        ref = scan_roots(wi, r, eta, _x_max(wi, eta), points=40_000)
        assert got.size == ref.size, (wi, got, ref)
        assert np.allclose(got, ref, rtol=1e-9), (wi, got, ref)


@pytest.mark.parametrize("nu,eta", [(0.3, 0.5), (-0.9, 0.8), (0.49, 0.2), (0.3, 0.99)])
def test_roots_equal_the_mpmath_roots_of_gazis_determinant(nu, eta):
    """Each root at three frequencies against the root of the oracle's 40-digit
    determinant next to it: rtol 1e-11 (thin walls included: roots the double
    determinant cannot resolve are polished in mpmath)."""
    r = r_of(nu)
    roots = solve_roots(r, np.array([1.1, 4.3, 9.7]), eta=eta)
    for x, w in zip(roots.x, roots.w):
        assert abs(mp_root_near(x, w, r, eta) - x) <= 1e-11 * x, (x, w)


@pytest.mark.parametrize("nu", [0.3, -0.5])
@pytest.mark.parametrize("eta", [0.1, 0.5, 0.9])
def test_counts_at_fixed_k_equal_the_collocation_solver(nu, eta):
    r = r_of(nu)
    x = np.array([0.05, 0.9, 2.7, 6.0])
    q, _, w, _, conv, _, _ = frequencies_dimensionless(r, x, 18.0, eta=eta, rtol=1e-9)
    assert conv.all()
    for i, xi in enumerate(x):
        ref = frequencies(0, r, xi, 18.0, 60, eta=eta, family="longitudinal")
        got = np.sort(w[q == i])
        assert got.size == ref.size, (xi, got, ref)
        # the collocation's eigenvalues w^2 carry an absolute error (its operator's norm
        # grows as n^4): 5e-8 for thin walls at small w, where the tracer agrees with
        # the oracle's roots to 1e-15 (test above); this test is about the counts
        assert np.allclose(got ** 2, ref ** 2, rtol=1e-7, atol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("eta", [0.1, 0.5])
def test_counts_up_to_w100(eta):
    """omega b / c_s = 100: the I0/K0 pair carries the strongly evanescent fields (the
    fundamental basis would lose every digit there); counts and roots against collocation."""
    r = r_of(0.3)
    roots = solve_roots(r, np.array([60.0, 100.0]), eta=eta)
    for i, wi in enumerate((60.0, 100.0)):
        ref = wavenumbers(0, r, wi, 200, eta=eta, family="longitudinal", x_max=1.6 * wi + 2.0)
        got = np.sort(roots.x[roots.query == i])
        assert got.size == ref.size and np.allclose(got, ref, rtol=1e-7), (wi, got.size, ref.size)


@pytest.mark.parametrize("eta", [0.1, 0.5, 0.8])
def test_cutoffs_are_the_zeros_of_the_k0_factors_in_mpmath(eta):
    r = r_of(0.3)
    pipe = ph.Pipe.from_speeds(inner_radius=eta, outer_radius=1.0, density=1.0,
                               c_p=1.0 / math.sqrt(r), c_s=1.0)
    f, why = ph.cutoff_frequencies(pipe, 6, with_factors=True)
    w = 2 * math.pi * f  # c_s = b = 1
    assert np.all(np.diff(w) > 0)
    for wi, name in zip(w, why):
        if name == "shear":
            g = lambda v: (mpmath.besselj(1, v * eta) * mpmath.bessely(1, v)  # noqa: E731
                           - mpmath.besselj(1, v) * mpmath.bessely(1, v * eta))
        else:
            g = lambda v: mp_k0_radial_factor(v, r, eta)  # noqa: E731
        assert name in ("shear", "dilatational")
        assert g(wi * (1 - 1e-9)) * g(wi * (1 + 1e-9)) < 0, (wi, name)
    # every branch starts at a cutoff: the traced branches at k -> 0 are L(0,1) and these
    roots = solve_roots(r, np.array([w[-1] * 1.0001]), eta=eta)
    assert np.allclose(roots.cutoffs[1:7], w, rtol=1e-14)


@pytest.mark.parametrize("eta", [0.0001, 0.5, 0.8])
def test_love_long_wave_limit(eta):
    """c / c_0 = 1 - nu^2 x^2 (1 + eta^2) / 4 + O(x^4) (Love): the remainder divided by
    x^4 is the same at x = 0.01, 0.02 and 0.04 (to 2 %), and of the size of the solid
    rod's (|R| < 0.05)."""
    nu = 0.3
    r = r_of(nu)
    c0 = math.sqrt(2 * (1 + nu))
    rem = []
    for x in (0.01, 0.02, 0.04):
        w = c0 * x * (1 - nu * nu * x * x * (1 + eta * eta) / 4)  # a guess near the root
        roots = solve_roots(r, np.array([w]), eta=eta)
        xr = roots.x[roots.mode == 1][0]
        rem.append((w / xr / c0 - (1 - nu * nu * xr * xr * (1 + eta * eta) / 4)) / xr ** 4)
    assert np.allclose(rem, rem[0], rtol=0.02) and abs(rem[0]) < 0.05, rem


def test_a_tiny_frequency_uses_the_love_series():
    r = r_of(0.3)
    roots = solve_roots(r, np.array([1e-70, 1.0]), eta=0.5)
    i = roots.query == 0
    assert roots.x[i][0] == pytest.approx(1e-70 / math.sqrt(2.6), rel=1e-15)


def test_group_velocity_is_the_slope_of_the_oracle_roots():
    """dw/dx at a root against a central difference of the oracle's roots in w."""
    r, eta = r_of(0.3), 0.5
    w0, h = 7.0, 1e-5
    roots = solve_roots(r, np.array([w0]), eta=eta)
    lo, hi = (scan_roots(w0 + s, r, eta, _x_max(w0, eta)) for s in (-h, h))
    for x, s in zip(roots.x, roots.slope):
        j = np.argmin(np.abs(lo - x))
        fd = 2 * h / (hi[np.argmin(np.abs(hi - x))] - lo[j])
        assert abs(fd - s) <= 1e-6 * abs(s), (x, s, fd)


def test_zero_group_velocity_points_are_double_roots_of_the_oracle():
    """Both ZGV points of L(0,n) below omega b / c_s = 20 (eta 0.5): the oracle has two
    roots near it just above its frequency and none just below, and D_x = 0 there."""
    r, eta = r_of(0.3), 0.5
    pts = zgv_dimensionless(r, 20.0, eta=eta)
    assert [p[0] for p in pts] == [4, 6]
    for _, x, w in pts:
        above = scan_roots(w * (1 + 1e-6), r, eta, 2 * w, points=200_000)
        below = scan_roots(w * (1 - 1e-6), r, eta, 2 * w, points=200_000)
        # 1e-6 above the point its two roots are +-sqrt(2e-6 w / w_xx) apart (0.04 for L(0,6))
        assert np.sum(np.abs(above - x) < 0.1) == 2 and np.sum(np.abs(below - x) < 0.1) == 0
        with mpmath.workdps(40):
            d = mpmath.diff(lambda v: mp_gazis_det(v, w, r, eta), x)
            scale = abs(mp_gazis_det(x * 1.01, w, r, eta)) / (0.01 * x)
        assert abs(d) <= 1e-8 * scale


def test_pipe_dispersion_through_the_public_api():
    pipe = ph.Pipe(inner_radius=0.025, outer_radius=0.05, density=7850.0, youngs_modulus=210e9,
                   poisson_ratio=0.3)
    f = np.linspace(0.0, 150e3, 151)
    c = ph.dispersion(pipe, f)
    assert c.family == "longitudinal" and c.branches[0].label == "L(0,1)"
    x = c.branch(1).wavenumber[1] * pipe.outer_radius  # Love: c / c_0 = 1 - nu^2 x^2 (1 + eta^2) / 4
    love = pipe.c_bar * (1 - 0.09 * x * x * 1.25 / 4)
    assert c.branch(1).phase_velocity[1] == pytest.approx(love, rel=1e-6)  # + O(x^4)
    fc, why = ph.cutoff_frequencies(pipe, 3, with_factors=True)
    assert np.allclose([b.cutoff_hz for b in c.branches[1:4]], fc, rtol=1e-12)
    m = ph.modes_at(pipe, 120e3, precision="mpmath")
    m2 = ph.modes_at(pipe, 120e3)
    assert np.allclose(m.wavenumber, m2.wavenumber, rtol=1e-12)
    d = c.to_dict()
    assert d["pipe"]["inner_radius_m"] == 0.025
    z = ph.zgv_points(pipe, fmax=150e3)
    assert z.label == ("L(0,4)",)


def test_cli_curves_of_a_pipe(tmp_path):
    from pochhammer.cli import main

    out = tmp_path / "c.csv"
    assert main(["curves", "--inner-radius", "0.025", "--radius", "0.05", "--fmax", "150e3",
                 "--points", "16", "--csv", str(out)]) == 0
    text = out.read_text()
    assert "L(0,4)" in text or ",4," in text


def test_a_thin_wall_root_frequencies_at_cannot_resolve_in_double_is_polished_in_mpmath():
    """At the default rtol a thin brass pipe's L(0,1) at k b = 3 is beyond the double
    determinant's resolution; frequencies_at solves it again in mpmath, and the oracle's
    mpmath root at the frequency it returns is k b = 3 to 1e-11 (at rtol 1e-8 the double
    root is returned, good to that)."""
    p = ph.Pipe(inner_radius=0.0095, outer_radius=0.01, density=8500.0, youngs_modulus=100e9,
                poisson_ratio=0.34)
    for rtol, tol in ((1e-12, 1e-11), (1e-8, 1e-7)):
        c = ph.frequencies_at(p, [300.0], fmax=200e3, rtol=rtol)
        f1 = c.branch(1).frequency[0]
        w = 2 * math.pi * f1 * p.outer_radius / p.c_s
        assert abs(mp_root_near(3.0, w, p.speed_ratio_squared, 0.95) - 3.0) <= tol * 3.0


def test_frequencies_at_takes_one_mpmath_step_where_quadratic_convergence_certifies_it(monkeypatch):
    """nu 0.3, eta 0.9 at k b 2.4-2.9: L(0,n) roots in w that the double determinant
    resolves only to 1e-12-1e-11, above rtol 1e-12. One Newton step in w in mpmath from
    the double root, certified by its quadratic convergence, gives the oracle's 40-digit
    root to 1e-14 and the slope dw/dx of its curve to 2e-14 (by central differences of
    the oracle at 60 digits), on one mpmath evaluation per root."""
    import pochhammer._kview as kview
    from spies import count_mp_evaluations

    polished = count_mp_evaluations(monkeypatch, kview, "_mp_w")
    r, eta = r_of(0.3), 0.9
    x = np.linspace(0.01, 40.0, 400)[24:30]
    q, _, w, s, conv, _, _ = frequencies_dimensionless(r, x, 20.0, eta=eta)
    assert conv.all()
    assert len(polished) >= 6  # the bound still sends them to mpmath
    assert [n for _, n in polished] == [1] * len(polished)
    for a, _ in polished:
        xi, w0 = float(a[0]), float(a[1])
        i = int(np.argmin(np.abs(x[q] - xi) + np.abs(w - w0)))
        with mpmath.workdps(40):
            ref = float(mpmath.findroot(lambda v: mp_gazis_det(xi, v, r, eta, 40), mpmath.mpf(w[i]),
                                        tol=mpmath.mpf(10) ** -30))
        assert abs(ref - w[i]) <= 1e-14 * ref, (xi, w[i], ref)
        with mpmath.workdps(60):
            h = mpmath.mpf(10) ** -20
            xr, wr = mpmath.mpf(xi), mpmath.mpf(ref)
            dx = mp_gazis_det(xr + h, wr, r, eta, 60) - mp_gazis_det(xr - h, wr, r, eta, 60)
            dw = mp_gazis_det(xr, wr + h, r, eta, 60) - mp_gazis_det(xr, wr - h, r, eta, 60)
            ref_slope = float(-dx / dw)
        assert abs(ref_slope - s[i]) <= 2e-14 * abs(ref_slope), (xi, s[i], ref_slope)


def test_the_first_mpmath_step_alone_is_taken_only_when_the_curvature_certifies_it(monkeypatch):
    """_mp_w's guard: with a curvature that forbids it (kappa 1e30) Newton goes on to a
    second evaluation and lands where the unguarded iteration does; with kappa 0 it stops
    after the first, and the slope is carried by the rate given."""
    import pochhammer._tracer as tracer
    from spies import count_mp_evaluations

    calls = count_mp_evaluations(monkeypatch, tracer, "_mp_w")
    r, eta, x = r_of(0.3), 0.9, float(np.linspace(0.01, 40.0, 400)[24])
    q, _, w, _, _, _, _ = frequencies_dimensionless(r, np.array([x]), 20.0, eta=eta)
    w0 = float(w[0]) * (1 + 3e-11)  # a double root a few units of its bound off
    plain = tracer._mp_w(x, w0, r, 35, 0, eta=eta, tol=1e-15)
    forbid = tracer._mp_w(x, w0, r, 35, 0, eta=eta, tol=1e-15, curvature=(1e30, 0.0))
    allow = tracer._mp_w(x, w0, r, 35, 0, eta=eta, tol=1e-15, curvature=(0.0, 2000.0))
    n_plain, n_forbid, n_allow = (n for _, n in calls[-3:])
    assert n_forbid == n_plain >= 2 and n_allow == 1
    assert forbid == plain
    assert abs(allow[0] - plain[0]) <= 1e-15 * plain[0]
    step = w0 - allow[0]
    # the carried slope: the first iterate's, minus rate * step
    first = tracer._mp_w(x, w0, r, 35, 0, eta=eta, tol=1e-15, curvature=(0.0, 0.0))
    # (step, from the returned floats, is good to an ulp of w over 5e-11 of it)
    assert abs(allow[1] - (first[1] - 2000.0 * step)) <= 1e-5 * abs(2000.0 * step)
    assert abs(allow[1] - first[1]) >= 1e-8  # the carry is there to see


@pytest.mark.parametrize("nu, eta", [(0.3, 0.5), (-0.7, 0.2), (0.0, 0.8), (0.45, 0.9)])
def test_the_partials_in_a_and_b_are_the_mpmath_determinants_differences(nu, eta):
    """combine_pipe_l_ab's analytic D_A and D_B (the resolution bound's A-and-B term)
    against central differences of the mpmath determinant at 40 digits, in r at fixed x
    and w (A alone moves) and in w at fixed x and r w^2 (B alone), compared as D_A / D_x
    and D_B / D_x at the tracer's roots (where the table's and mpmath's choice of scale
    drops out) on both sides of the switch to the (I0, K0) pair; and D_w = 2 w (r D_A +
    D_B) against pipe_det's own D_w."""
    from pochhammer import _kernels as K
    from pochhammer._pipe_longitudinal import (_HEADER, combine_pipe_l_ab, mp_pipe_determinant, pipe_det,
                                               pipe_values)
    from pochhammer._tracer import _form, _table

    r = r_of(nu)
    nu0 = _form(r, 0, eta) == K.FORM_PIPE_L_NU0
    w = np.array([0.7, 3.3, 9.1, 17.5, 30.0])
    roots = solve_roots(r, w, eta=eta)
    tab = _table(r, eta, 0, 40.0)
    checked = switched = 0
    for x, wq in zip(roots.x, roots.w):
        if x <= 0.0:
            continue
        X = x * x
        mA, tA, vA = pipe_values(r * wq * wq - X, tab)
        mB, tB, vB = pipe_values(wq * wq - X, tab)
        D, Dx, Dw, P, D_A, D_B = combine_pipe_l_ab(x, wq, r, tab[0, _HEADER, 0, 0], mA, tA, vA, mB, tB, vB, nu0)
        assert (D, Dx) == tuple(pipe_det(x, wq, r, tab, nu0)[:2])
        assert abs(Dw - pipe_det(x, wq, r, tab, nu0)[2]) <= 1e-12 * (abs(wq * r * D_A) + abs(wq * D_B)) * 2
        fa, fb = ab_partials_over_dx(lambda xx, ww, rr, ctx: mp_pipe_determinant(xx, ww, rr, eta, ctx, nu0), x, wq, r)
        scale = abs(r * wq * wq * D_A / Dx) + abs(wq * wq * D_B / Dx)  # the bound's A-and-B term
        assert abs(D_A / Dx - fa) * abs(r * wq * wq) <= 1e-9 * scale, (x, wq)
        assert abs(D_B / Dx - fb) * wq * wq <= 1e-9 * scale, (x, wq)
        checked += 1
        switched += mA == 1 or mB == 1
    assert checked >= 8 and switched >= 2, (checked, switched)
