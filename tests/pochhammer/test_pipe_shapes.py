"""Mode shapes and energy velocity of a pipe's L(0,n) and F(m,n), checked without
references: zero traction on both free surfaces, the Navier equations inside the wall
(the profile differentiated spectrally, apart from the code's own derivatives), the
energy velocity equal to the tracer's group velocity, and kinetic = potential energy."""

import math

import numpy as np
import pytest
from numpy.polynomial import chebyshev as C
from oracles import r_of

import pochhammer as ph
from pochhammer._pipe_shapes import pipe_energy_velocity_dimensionless, pipe_mode_shape_dimensionless
from pochhammer._tracer import solve_roots


def _navier_residual(m, x, w, ratio, eta, degree=59):
    """Largest residual of the three Navier equations at interior points, relative to
    their largest term, from a Chebyshev interpolant of the profile (of ``degree``: the
    interpolant's second derivative amplifies the profile's rounding by about degree^4
    (2 / (1 - eta))^2, so a thin wall, across which every field is nearly a polynomial of
    low degree, is checked with a lower one)."""
    lam = 1.0 / ratio - 2.0
    t = np.cos(np.pi * (np.arange(degree + 1) + 0.5) / (degree + 1))
    r = eta + (1.0 - eta) * (t + 1.0) / 2.0
    (U, V, W), _, _ = pipe_mode_shape_dimensionless(m, x, w, ratio, eta, r)
    fit = [C.Chebyshev.fit(r, f, degree, domain=[eta, 1.0]) for f in (U, V, W)]
    ri = eta + (1.0 - eta) * np.linspace(0.1, 0.9, 7)
    (u, v, z), (u1, v1, z1), (u2, v2, z2) = ([p.deriv(k)(ri) for p in fit] for k in (0, 1, 2))
    d = u1 + (u + m * v) / ri - x * z
    d1 = u2 + (u1 + m * v1) / ri - (u + m * v) / ri ** 2 - x * z1
    terms = [
        (u2, u1 / ri, -(m * m + 1) * u / ri ** 2, -2 * m * v / ri ** 2, -x * x * u, (lam + 1) * d1,
         w * w * u),
        (v2, v1 / ri, -(m * m + 1) * v / ri ** 2, -2 * m * u / ri ** 2, -x * x * v, -(lam + 1) * m * d / ri,
         w * w * v),
        (z2, z1 / ri, -m * m * z / ri ** 2, -x * x * z, (lam + 1) * x * d, w * w * z),
    ]
    res = 0.0
    for eq in terms:
        scale = max(np.max(np.abs(t_)) for t_ in eq)
        if scale > 0:
            res = max(res, float(np.max(np.abs(sum(eq)))) / scale)
    return res


CASES = [(0.3, 0.5, 0, 6.0), (0.3, 0.1, 0, 9.0), (0.3, 0.95, 0, 4.0), (0.3, 0.5, 1, 6.0),
         (-0.5, 0.1, 3, 7.0), (0.3, 0.9, 2, 8.0), (0.49, 0.5, 10, 14.0), (0.3, 0.5, 1, 0.05)]


@pytest.mark.parametrize("nu,eta,m,w", CASES)
def test_shapes_are_free_on_both_surfaces_obey_navier_and_carry_energy_at_c_g(nu, eta, m, w, degree=59):
    ratio = r_of(nu)
    roots = solve_roots(ratio, np.array([w]), order=m, eta=eta)
    assert roots.x.size >= 1
    for x, ww, s in zip(roots.x, roots.w, roots.slope):
        _, _, trac = pipe_mode_shape_dimensionless(m, x, ww, ratio, eta, np.linspace(eta, 1, 5))
        assert trac <= 1e-11, (x, trac)
        assert _navier_residual(m, x, ww, ratio, eta, degree) <= 1e-7, x
        ce, tv, _ = pipe_energy_velocity_dimensionless(m, x, ww, ratio, eta)
        assert abs(ce - s) <= 1e-10 * max(1.0, abs(s)), (x, ce, s)
        assert abs(tv - 1.0) <= 1e-10, (x, tv)


#: F(1,1) near the origin, where every field of Gazis's 6x6 tends to one rigid motion
#: and the double-precision profile loses digits (c_e was 1e-9 to 1e-7 off c_g here).
LOW_CASES = [(0.3, 0.5, 1, 6e-4), (-0.5, 0.5, 1, 3.7e-4), (0.45, 0.9, 1, 2e-3), (0.3, 0.2, 1, 6e-5),
             (-0.5, 0.5, 1, 0.012), (0.3, 0.8, 1, 2e-4)]


@pytest.mark.parametrize("nu,eta,m,w", LOW_CASES)
def test_f11_near_the_origin_is_free_obeys_navier_and_carries_energy_at_c_g(nu, eta, m, w):
    # the Navier check's interpolant amplifies the profile's rounding by degree^4
    # (2 / (1 - eta))^2: at eta 0.9, 5e9 for degree 59, which put its residual at its own
    # noise (1.35e-7 with NumPy 2.4's least squares, below 1e-7 before); 30 resolves a
    # tenth of the radius's fields and amplifies 16 times less
    degree = 30 if eta >= 0.8 else 59
    test_shapes_are_free_on_both_surfaces_obey_navier_and_carry_energy_at_c_g(nu, eta, m, w, degree=degree)


#: L(0,1) at the lowest frequencies: the double profile left a surface traction of 1e-7
#: to 4e-5 of its largest stress there (its Bessel arguments fall below TINY_C), and was
#: refused; a profile whose double traction exceeds PIPE_SHAPE_MP_ABOVE is computed in
#: mpmath instead.
@pytest.mark.parametrize("nu,eta,w", [(0.3, 0.5, 1e-5), (-0.18, 0.49, 3e-5), (0.3, 0.1, 1e-5)])
def test_l01_at_the_lowest_frequencies_is_free_carries_energy_at_c_g_and_contracts_as_love_says(nu, eta, w):
    """Free on both surfaces, c_e = c_g, T = V, and Love's lateral contraction
    u_r = -nu r du_z/dz (U = nu x r W here) to O(x^2). (The spectral Navier check of the
    other cases cannot work here: W is 1 to 1e-10 across the wall, below what a
    double-precision profile can show of its second derivative.)"""
    ratio = r_of(nu)
    roots = solve_roots(ratio, np.array([w]), eta=eta)
    x, s = roots.x[0], roots.slope[0]
    r = np.linspace(eta, 1.0, 9)
    (U, _, W), _, trac = pipe_mode_shape_dimensionless(0, x, w, ratio, eta, r)
    assert trac <= 1e-11, trac
    assert np.max(np.abs(U - nu * x * r * W)) <= 1e-6 * abs(nu) * x
    ce, tv, _ = pipe_energy_velocity_dimensionless(0, x, w, ratio, eta)
    assert abs(ce - s) <= 1e-10 * s and abs(tv - 1.0) <= 1e-10, (ce, s, tv)


#: Walls whose F(m,n) the tracer follows on the transfer matrix (thin, and an auxetic pipe
#: whose 6x6 cannot resolve F(1,1)): their profiles come from it too. Gazis's fields gave
#: c_e 2.9e-9 off c_g for F(2,1) at eta = 0.99, w = 0.04 (2 kHz for b = 10 mm).
THIN_CASES = [(0.3, 0.99, 2, 0.04), (0.3, 0.99, 1, 0.5), (0.3, 0.99, 3, 6.0), (0.3, 0.97, 2, 14.0),
              (0.3, 0.95, 4, 3.0), (-0.9, 0.9, 1, 2.0)]


@pytest.mark.parametrize("nu,eta,m,w", THIN_CASES)
def test_thin_walls_shapes_are_free_obey_navier_and_carry_energy_at_c_g(nu, eta, m, w):
    from pochhammer._tracer import _thin_wall

    assert _thin_wall(r_of(nu), m, eta)
    # across these walls k (b - a) <= 1: degree 10 resolves the fields (the residual is 1e-9
    # to 2e-8 with it; at degree 8 truncation shows for k (b - a) = 1, above 12 rounding
    # for eta = 0.99)
    test_shapes_are_free_on_both_surfaces_obey_navier_and_carry_energy_at_c_g(nu, eta, m, w, degree=10)


@pytest.mark.parametrize("nu,eta,m,w", [(0.3, 0.9, 1, 3.0), (0.3, 0.9, 2, 12.0), (-0.5, 0.8, 3, 8.0)])
def test_the_walls_transfer_matrix_gives_gazis_fields_where_both_hold(nu, eta, m, w):
    """Two formulations apart: the state carried across the wall by the propagator
    (thin_fields) and Gazis's Bessel fields with the null vector of their traction matrix
    must give one profile (all nine arrays, derivatives included) where both are
    accurate."""
    from pochhammer import _pipe_shapes as S
    from pochhammer._pipe_thin import thin_fields

    ratio = r_of(nu)
    lam = 1.0 / ratio - 2.0
    roots = solve_roots(ratio, np.array([w]), order=m, eta=eta)
    r = np.concatenate([np.linspace(eta, 1.0, 9), [eta, 1.0]])

    def unit(f):
        comp = np.concatenate(f[:3])
        return [v / comp[np.argmax(np.abs(comp))] for v in f]

    for x, ww in zip(roots.x, roots.w):
        cols = S._columns(m, x, ww, ratio, eta, r)
        st = [S._stresses(c, m, x, lam) for c in cols]
        M = np.array([[s[row][k] for s in st] for k in (-2, -1) for row in ("rr", "rt", "rz")])
        norm = np.linalg.norm(M, axis=0)
        coef = np.linalg.svd(M / norm)[2][-1] / norm
        gazis = unit([sum(c * f[i] for c, f in zip(coef, cols)) for i in range(9)])
        carried = unit(thin_fields(m, x, ww, ratio, eta, r))
        assert max(float(np.max(np.abs(a - b))) for a, b in zip(gazis, carried)) <= 1e-11, x


@pytest.mark.parametrize("eta,m,w", [(0.5, 1, 6.0), (0.1, 4, 9.0)])
def test_the_divided_fields_used_next_to_the_shear_line_give_the_same_mode(monkeypatch, eta, m, w):
    """Within |B| < DIVIDED_BELOW (phase speed near c_s, where the plain SV and SH fields
    of each radial function are nearly dependent) the SV fields are replaced by
    [SV -+ x SH] / B. Forced everywhere, that basis gives the same free, energy-carrying
    mode at every root as the plain one."""
    import pochhammer._pipe_shapes as ps

    ratio = r_of(0.3)
    roots = solve_roots(ratio, np.array([w]), order=m, eta=eta)
    r = np.linspace(eta, 1.0, 9)
    plain = [pipe_mode_shape_dimensionless(m, x, w, ratio, eta, r)[0] for x in roots.x]
    monkeypatch.setattr(ps, "DIVIDED_BELOW", math.inf)
    for x, s, ref in zip(roots.x, roots.slope, plain):
        shape, _, trac = pipe_mode_shape_dimensionless(m, x, w, ratio, eta, r)
        ce, tv, _ = pipe_energy_velocity_dimensionless(m, x, w, ratio, eta)
        assert trac <= 1e-11 and abs(ce - s) <= 1e-10 and abs(tv - 1) <= 1e-10, (x, trac, ce, s)
        assert np.allclose(np.concatenate(shape), np.concatenate(ref), atol=1e-10)


def test_pipe_shapes_through_the_public_api(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    pipe = ph.Pipe(inner_radius=0.025, outer_radius=0.05, density=7850.0, youngs_modulus=210e9,
                   poisson_ratio=0.3)
    for family, order in (("longitudinal", 0), ("flexural", 2)):
        ms = ph.modes_at(pipe, 60e3, family=family, order=order)
        shape = ms.mode_shape(0)
        assert shape.r[0] == pytest.approx(0.025) and shape.r[-1] == pytest.approx(0.05)
        assert shape.traction_residual <= 1e-11
        assert max(np.max(np.abs(shape.u_r)), np.max(np.abs(shape.u_theta)), np.max(np.abs(shape.u_z))) == 1.0
        assert (np.max(np.abs(shape.u_theta)) > 0) == (order > 0)
        assert np.allclose(ms.energy_velocity, ms.group_velocity, rtol=1e-9)
        shape.plot()
    with pytest.raises(ValueError, match="outside the pipe's wall"):
        ms.mode_shape(0, r=[0.01])
    assert math.isfinite(ms.energy_velocity[0])


def test_an_end_force_on_a_pipe_launches_the_bar_wave_at_low_frequency():
    """L(0,1) of a pipe at low frequency is the bar wave: a unit axial force on the end
    of a semi-infinite pipe moves it at v = F / (rho c_0 A), so |u_z| = 1 / (omega rho
    c_0 A), A = pi (b^2 - a^2), up to Love's O((k b)^2)."""
    pipe = ph.Pipe(inner_radius=0.02, outer_radius=0.03, density=7850.0, youngs_modulus=210e9,
                   poisson_ratio=0.3)
    f = 500.0
    e = ph.excitation(pipe, [f], family="longitudinal", load="uniform")
    area = math.pi * (0.03 ** 2 - 0.02 ** 2)
    expect = 1.0 / (2 * math.pi * f * pipe.density * pipe.c_bar * area)
    assert e.label == ("L(0,1)",)
    assert abs(e.displacement[0, 2]) == pytest.approx(expect, rel=1e-4)


@pytest.mark.parametrize("family,order,freqs", [("longitudinal", 0, [40e3, 150e3]),
                                                ("flexural", 1, [20e3, 150e3])])
def test_a_pipe_with_a_pinhole_is_excited_as_the_solid_rod(family, order, freqs):
    """A pipe of radius ratio 0.005 differs from the solid rod by O(eta^2) = 3e-5 in its
    modes: its excitation (through the pipe's own fields and quadrature) equals the solid
    rod's (through the rod's) to 1e-3, mode by mode."""
    kw = dict(density=7850.0, youngs_modulus=210e9, poisson_ratio=0.3)
    rod = ph.Rod(radius=0.01, **kw)
    pipe = ph.Pipe(inner_radius=0.00005, outer_radius=0.01, **kw)
    er = ph.excitation(rod, freqs, family=family, order=order)
    ep = ph.excitation(pipe, freqs, family=family, order=order)
    assert er.label == ep.label and np.allclose(er.frequency, ep.frequency)
    scale = np.max(np.abs(er.displacement))
    assert np.allclose(ep.displacement, er.displacement, rtol=1e-3, atol=1e-3 * scale)


def test_a_profile_that_misses_its_free_surfaces_is_refused_everywhere_it_is_used(monkeypatch):
    """With the tolerance forced to 0 every profile fails the check: mode_shape,
    energy_velocity and excitation of a pipe's L/F all refuse it, naming the cause."""
    import pochhammer._results as res

    pipe = ph.Pipe(inner_radius=0.025, outer_radius=0.05, density=7850.0, youngs_modulus=210e9,
                   poisson_ratio=0.3)
    ms = ph.modes_at(pipe, 60e3, family="flexural", order=1)
    monkeypatch.setattr(res, "PIPE_SHAPE_TRACTION_TOL", 0.0)
    for call in (lambda: ms.mode_shape(0), lambda: ms.energy_velocity,
                 lambda: ph.excitation(pipe, [60e3], family="flexural", order=1)):
        with pytest.raises(ph.TracerError, match="surface traction of .* PIPE_SHAPE_TRACTION_TOL"):
            call()
