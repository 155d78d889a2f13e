"""F(m,n) of a solid rod against oracles that share no code with the tracer.

The oracle (flex_oracle) builds the plain (P, SV, SH) traction determinant from the
displacement fields and Hooke's law with mpmath's complex Bessel functions and divides
it by B; roots come from its own scan and mpmath bisection. Closed forms: the axial-shear
cutoffs J_m'(w) = 0, Euler-Bernoulli and Hutchinson's coefficient for F(1,1), the
Rayleigh speed.
"""

import math

import flex_oracle as fo
import mpmath
import numpy as np
import pytest
from oracles import r_of
from scipy import special

from pochhammer._flexural import combine_flexural, cutoffs_flexural, mp_g_set
from pochhammer._rod import rayleigh_speed_ratio
from pochhammer._tracer import solve_roots


@pytest.mark.parametrize("m", [1, 2, 3, 7, 12])
def test_closed_form_matrix_is_the_plain_determinant_over_B(m):
    rng = np.random.default_rng(m)
    r = r_of(0.3)
    with mpmath.workdps(40):
        for x, w in rng.uniform(0.05, 15.0, size=(12, 2)):
            xm, wm, rm = mpmath.mpf(x), mpmath.mpf(w), mpmath.mpf(r)
            ga = mp_g_set(mpmath.mp, rm * wm * wm - xm * xm, m)
            gb = mp_g_set(mpmath.mp, wm * wm - xm * xm, m)
            D = combine_flexural(xm, wm, rm, m, *ga, *gb)[0]
            assert abs(D / fo.det_mp(m, x, w, r) - 1) < mpmath.mpf(10) ** -30, (x, w)


def test_partials_are_the_derivatives_of_the_determinant():
    r = r_of(0.25)
    with mpmath.workdps(40):
        for m, x, w in [(1, 0.7, 1.1), (2, 3.0, 2.5), (4, 6.0, 9.0), (10, 2.0, 14.0)]:
            rm = mpmath.mpf(r)

            def D(xx, ww):
                return combine_flexural(xx, ww, rm, m, *mp_g_set(mpmath.mp, rm * ww * ww - xx * xx, m),
                                        *mp_g_set(mpmath.mp, ww * ww - xx * xx, m))

            _, Dx, Dw = D(mpmath.mpf(x), mpmath.mpf(w))
            assert abs(Dx / mpmath.diff(lambda t: D(t, mpmath.mpf(w))[0], x) - 1) < 1e-20
            assert abs(Dw / mpmath.diff(lambda t: D(mpmath.mpf(x), t)[0], w) - 1) < 1e-20


def _compare(m, nu, ws, *, rtol=1e-10):
    r = r_of(nu)
    roots = solve_roots(r, np.asarray(ws), order=m)
    assert roots.converged.all()
    for q, w in enumerate(ws):
        ref = np.array([float(v) for v in fo.roots_at_w(m, r, w)])
        got = np.sort(roots.x[roots.query == q])
        assert got.size == ref.size, f"m={m} nu={nu} w={w}: tracer {got.size} roots, oracle {ref.size}"
        assert np.allclose(got, ref, rtol=rtol, atol=0), (m, nu, w, got, ref)


@pytest.mark.parametrize("nu", [-0.9, -0.3, 0.0, 0.25, 0.3, 0.49])
@pytest.mark.parametrize("m", [1, 2, 3])
def test_every_root_against_the_oracle(m, nu):
    _compare(m, nu, [0.4, 1.9, 2.33, 4.0, 7.3, 11.0])


@pytest.mark.parametrize("m", [5, 10])
def test_high_orders_against_the_oracle(m):
    _compare(m, 0.3, [m + 0.5, 1.5 * m + 2.0])


@pytest.mark.slow
@pytest.mark.parametrize("nu", [-0.9, 0.3, 0.49])
def test_every_root_against_the_oracle_up_to_w40(nu):
    rng = np.random.default_rng(7)
    for m in (1, 2, 4):
        _compare(m, nu, np.sort(rng.uniform(12.0, 40.0, 5)))


def test_no_root_on_the_spurious_line_c_equals_c_s():
    # the plain determinant vanishes on the whole line x = w; a scan of it reports x = 4
    roots = solve_roots(r_of(0.3), [4.0], order=1)
    assert np.all(np.abs(roots.x - 4.0) > 1e-3)
    assert roots.x.size == 3


def test_a_true_root_on_the_line_c_equals_c_s():
    # F(2,n) crosses phase speed c_s near w = 4.1123 (nu = 0.3): find w where a root has
    # x = w exactly, from the closed form's value on the line, and check the tracer has it
    r = r_of(0.3)
    with mpmath.workdps(30):
        def on_line(w):
            w = mpmath.mpf(w)
            return combine_flexural(w, w, mpmath.mpf(r), 2, *mp_g_set(mpmath.mp, (r - 1) * w * w, 2),
                                    *mp_g_set(mpmath.mp, mpmath.mpf(0), 2))[0]
        wc = float(mpmath.findroot(on_line, 4.11))
    assert abs(wc - 4.1123) < 1e-4
    roots = solve_roots(r, [wc], order=2)
    assert np.min(np.abs(roots.x - wc)) < 1e-9 * wc


def test_backward_wave_has_both_roots():
    # F(2,1) starts at its plane-strain cutoff 2.3479 going backwards; ZGV at 2.3142
    roots = solve_roots(r_of(0.3), [2.33], order=2)
    assert list(roots.mode) == [1, 1]
    assert roots.slope[0] < 0 < roots.slope[1]  # the smaller k is the backward wave


def test_axial_shear_cutoffs_are_bessel_derivative_zeros():
    for m in (1, 2, 5):
        w, factor = cutoffs_flexural(r_of(0.3), m, 20.0)
        shear = w[factor == "axial shear"]
        ref = special.jnp_zeros(m, shear.size)
        assert np.allclose(shear, ref, rtol=1e-14)


def test_plane_strain_cutoffs_against_the_oracle_and_published_values():
    # FAMILIES-independent check: sign changes of the oracle determinant at tiny k
    r = r_of(0.3)
    for m, published in [(1, [2.8171, 6.4189, 7.1010]), (2, [2.3479, 4.3884, 7.8886, 9.4607])]:
        w, factor = cutoffs_flexural(r, m, 9.5)
        plane = w[factor == "plane strain"]
        assert np.allclose(plane, published, atol=6e-5)
        with mpmath.workdps(30):
            for v in plane:
                def f(t):
                    return fo.det_mp(m, mpmath.mpf("1e-12"), t, r)
                assert mpmath.sign(f(v * (1 - 1e-9))) != mpmath.sign(f(v * (1 + 1e-9)))


def test_cutoffs_are_where_branches_start():
    roots = solve_roots(r_of(0.25), [6.0], order=1)
    w, _ = cutoffs_flexural(r_of(0.25), 1, 6.0)
    assert roots.x.size == w.size + 1  # every cutoff below 6 plus F(1,1)


def _hutchinson_a2(nu):
    kappa = 6 * (1 + nu) ** 2 / (7 + 12 * nu + 4 * nu * nu)
    return (1 + 2 * (1 + nu) / kappa) / 8


@pytest.mark.parametrize("nu", [0.25, 0.3])
def test_f11_euler_bernoulli_and_hutchinson(nu):
    """w = (c_0/c_s) x^2 / 2 (1 - a2 x^2 + a4 x^4): a2 by Richardson from two roots."""
    r = r_of(nu)
    c0 = math.sqrt(2 * (1 + nu))
    x1, x2 = 0.002, 0.004
    # the frequencies of those k on Euler-Bernoulli-Timoshenko, then the tracer's exact k
    a2h = _hutchinson_a2(nu)
    ws = [0.5 * c0 * x * x * (1 - a2h * x * x) for x in (x1, x2)]
    roots = solve_roots(r, ws, order=1, rtol=1e-15)
    est = []
    for q, w in enumerate(ws):
        x = float(roots.x[roots.query == q][0])
        est.append((x, (1 - 2 * w / (c0 * x * x)) / (x * x)))
    (xa, aa), (xb, ab) = est
    a2 = (xb * xb * aa - xa * xa * ab) / (xb * xb - xa * xa)
    assert abs(a2 - a2h) < 1e-8 * a2h
    assert abs(a2 - {0.3: 0.476282051, 0.25: 0.466666667}[nu]) < 1e-8


@pytest.mark.parametrize("nu", [-0.9, 0.0, 0.3, 0.49])
def test_f11_from_the_origin_against_mpmath(nu):
    """Down to w = 1e-300 (the series), through the region solved in mpmath."""
    r = r_of(nu)
    ws = [1e-300, 1e-80, 1e-20, 1e-9, 1e-5, 1e-3, 0.03, 0.1, 0.3, 0.6, 1.0]
    roots = solve_roots(r, ws, order=1)
    assert roots.converged.all()
    c0 = math.sqrt(2 * (1 + nu))
    for q, w in enumerate(ws):
        x = roots.x[(roots.query == q) & (roots.mode == 1)]
        assert x.size == 1
        x = float(x[0])
        if w < 1e-20:  # Euler-Bernoulli is exact to double here
            assert abs(x / math.sqrt(2 * w / c0) - 1) < 1e-15
            continue
        with mpmath.workdps(60 + int(6 * math.log10(1 / x))):
            ref = mpmath.findroot(lambda t: fo.det_mp(1, t, w, r), x)
        assert abs(x / float(ref) - 1) < 1e-12, (w, x, ref)


def test_f11_tends_to_rayleigh_from_below():
    nu = 0.3
    r = r_of(nu)
    cr = rayleigh_speed_ratio(nu)
    ws = np.array([20.0, 40.0, 80.0])
    roots = solve_roots(r, ws, order=1)
    c = np.array([ws[q] / roots.x[roots.query == q].max() for q in range(3)])  # slowest root
    assert np.all(c < cr) and np.all(np.diff(cr - c) < 0)
    assert cr - c[-1] < 2e-3


def test_group_velocity_is_the_oracle_implicit_derivative():
    r = r_of(0.3)
    ws = [1.0, 3.0, 6.5]
    for m in (1, 3):
        roots = solve_roots(r, ws, order=m)
        with mpmath.workdps(30):
            for i in range(roots.x.size):
                x, w = roots.x[i], roots.w[i]
                dx = mpmath.diff(lambda t: fo.det_mp(m, t, w, r), x)
                dw = mpmath.diff(lambda t: fo.det_mp(m, x, t, r), w)
                assert abs(roots.slope[i] - float(-dx / dw)) < 1e-9 * max(1.0, abs(roots.slope[i]))


@pytest.mark.parametrize("dnu", [1e-9, 1e-6])
def test_near_coincident_cutoffs_of_the_two_factors(dnu):
    """At nu = 0.38259686930850 a plane-strain cutoff of F(1,n) meets the axial-shear one
    at J1' = 0 (w = 8.5363); just off it both branches are traced, against the oracle."""
    from scipy.optimize import brentq

    from pochhammer._flexural import plane_strain_factor

    j = special.jnp_zeros(1, 3)[2]
    nu0 = brentq(lambda nu: float(plane_strain_factor(j, r_of(nu), 1)), 0.35, 0.4, xtol=1e-16)
    w, _ = cutoffs_flexural(r_of(nu0 + dnu), 1, 9.0)
    assert np.min(np.diff(w)) < 1e-4  # the pair is there, and close
    _compare(1, nu0 + dnu, [j + 1e-3, j + 0.3, j + 2.0])


def _coincident_nu(f, lo, hi):
    from scipy.optimize import brentq
    return brentq(f, lo, hi, xtol=1e-16)


@pytest.mark.parametrize("family", ["longitudinal", "flexural"])
def test_exactly_coincident_cutoffs_are_traced(family):
    """Where a cutoff of one k = 0 factor equals one of the other (to 1e-15), the two
    branches meet at a conical point (w = w_c +- c x); both are traced from k a = X_SPLIT
    and every root matches the oracle to its conditioning."""
    import mp_oracle

    from pochhammer._flexural import plane_strain_factor
    from pochhammer._tracer import cutoffs_dimensionless

    if family == "longitudinal":
        j = special.jn_zeros(1, 1)[0]

        def g(nu):
            s = j * math.sqrt(r_of(nu))
            return 2 * special.j1(s) / s - special.j0(s) / r_of(nu)

        nu = _coincident_nu(g, 0.2, 0.35)
        assert np.min(np.diff(cutoffs_dimensionless(r_of(nu), j + 1))) < 1e-12
        order = 0
    else:
        j = special.jnp_zeros(1, 3)[2]
        nu = _coincident_nu(lambda v: float(plane_strain_factor(j, r_of(v), 1)), 0.35, 0.4)
        assert np.min(np.diff(cutoffs_flexural(r_of(nu), 1, j + 1)[0])) < 1e-12
        order = 1
    r = r_of(nu)
    ws = [j - 0.05, j + 1e-4, j + 0.3, j + 2.0]
    roots = solve_roots(r, ws, order=order)
    assert roots.converged.all()
    for q, w in enumerate(ws):
        if order == 0:
            xs, _ = mp_oracle.roots_at_w(r, w, windows=[(1e-8, 0.01)], window_points=2000)
            ref = np.array([float(v) for v in xs])
        else:
            ref = np.array([float(v) for v in fo.roots_at_w(1, r, w, points=200_000)])
        got = np.sort(roots.x[roots.query == q])
        assert got.size == ref.size, (w, got, ref)
        # conditioning near the conical point: |w / (x dw/dx)| ~ w / x
        assert np.allclose(got, ref, rtol=1e-10 + 1e-15 * w / np.min(ref), atol=0), (w, got, ref)
