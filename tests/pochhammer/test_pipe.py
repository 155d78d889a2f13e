"""Pipe: the geometry, and its torsional modes against the collocation eigen solver."""

import math

import numpy as np
import pytest

import pochhammer as ph
from pochhammer.bench.collocation import frequencies


def _pipe(eta, nu=0.3):
    return ph.Pipe(inner_radius=eta * 0.05, outer_radius=0.05, density=7850.0,
                   youngs_modulus=200e9, poisson_ratio=nu)


def test_geometry_is_validated():
    p = _pipe(0.5)
    assert p.radius == p.outer_radius and p.radius_ratio == 0.5 and p.thickness == pytest.approx(0.025)
    with pytest.raises(ValueError, match="inner_radius"):
        ph.Pipe(inner_radius=0.06, outer_radius=0.05, density=1.0, youngs_modulus=1.0, poisson_ratio=0.3)
    with pytest.raises(ValueError, match="MAX_RADIUS_RATIO"):
        ph.Pipe(inner_radius=0.04999, outer_radius=0.05, density=1.0, youngs_modulus=1.0,
                poisson_ratio=0.3)
    # the limit itself, as a user forms it (0.99 * b / b is 0.99 + 1 ulp), is accepted as given
    for outer in (0.01, 0.05, 0.3, 1.7):
        thin = ph.Pipe(inner_radius=0.99 * outer, outer_radius=outer, density=1.0,
                       youngs_modulus=1.0, poisson_ratio=0.3)
        assert thin.inner_radius == 0.99 * outer
    with pytest.raises(ValueError, match="MAX_RADIUS_RATIO"):
        ph.Pipe(inner_radius=0.9900001, outer_radius=1.0, density=1.0, youngs_modulus=1.0,
                poisson_ratio=0.3)
    with pytest.raises(ValueError, match="poisson_ratio"):
        ph.Pipe(inner_radius=0.01, outer_radius=0.05, density=1.0, youngs_modulus=1.0, poisson_ratio=0.5)
    with pytest.raises(ValueError, match="inner_radius"):
        ph.Pipe(inner_radius=0.0, outer_radius=0.05, density=1.0, youngs_modulus=1.0, poisson_ratio=0.3)
    q = ph.Pipe.from_speeds(inner_radius=0.01, outer_radius=0.02, density=7850.0, c_p=p.c_p, c_s=p.c_s)
    assert q.youngs_modulus == pytest.approx(p.youngs_modulus) and q.poisson_ratio == pytest.approx(0.3)


@pytest.mark.parametrize("eta", [0.1, 0.5, 0.8, 0.95, 0.99])
def test_torsional_against_collocation(eta):
    p = _pipe(eta)
    r = p.speed_ratio_squared
    w_max = 40.0 if eta < 0.9 else 2 * math.pi / (1 - eta) + 5.0
    fmax = w_max * p.c_s / (2 * math.pi * p.radius)
    for x in (0.0, 0.7, 3.0):
        ref = frequencies(0, r, x, w_max, 60, eta=eta, family="torsional")
        c = ph.frequencies_at(p, [x / p.radius], fmax=fmax, family="torsional")
        got = np.sort([float(b.frequency[0]) for b in c.branches]) * 2 * math.pi * p.radius / p.c_s
        assert got.size == ref.size, (eta, x, got, ref)
        # compared in w^2, the eigenvalue (sqrt amplifies the solver's noise near w = 0)
        assert np.allclose(got ** 2, ref ** 2, rtol=1e-9, atol=1e-10 * w_max ** 2)


def test_torsional_published_cutoffs_and_plate_limit():
    for eta, published in [(0.8, [15.8553]), (0.5, [6.8138, 12.8555, 19.0457])]:
        p = _pipe(eta)
        w = ph.cutoff_frequencies(p, len(published), family="torsional") * 2 * math.pi * p.radius / p.c_s
        assert np.allclose(w, published, atol=6e-5)
    p = _pipe(0.99)  # thin wall: the plate's SH modes, q_n -> (n - 1) pi / (1 - eta)
    w = ph.cutoff_frequencies(p, 3, family="torsional") * 2 * math.pi * p.radius / p.c_s
    plate = np.arange(1, 4) * math.pi / 0.01
    assert np.allclose(w, plate, rtol=2e-4)


def test_torsional_dispersion_is_exact_and_t01_is_c_s():
    p = _pipe(0.6)
    c = ph.dispersion(p, np.linspace(0, 300e3, 31), family="torsional")
    assert np.allclose(c.branch(1).phase_velocity, p.c_s, rtol=1e-15)
    for b in c.branches[1:]:
        assert np.allclose(b.group_velocity * b.phase_velocity, p.c_s ** 2, rtol=1e-12)
    d = c.to_dict()
    assert d["pipe"]["inner_radius_m"] == p.inner_radius and d["family"] == "torsional"
    m = ph.modes_at(p, 250e3, family="torsional", precision="mpmath")
    assert np.allclose(m.wavenumber, ph.modes_at(p, 250e3, family="torsional").wavenumber, rtol=1e-13)


def test_a_radius_outside_the_wall_is_refused_clearly():
    p = _pipe(0.5)
    with pytest.raises(ValueError, match="outside the pipe's wall"):
        ph.modes_at(p, 1e5, family="torsional").mode_shape(0, r=[0.0])


@pytest.mark.parametrize("eta", [0.1, 0.5, 0.95])
def test_pipe_torsional_shapes_are_free_on_both_surfaces_and_obey_navier(eta):
    """No reference needed: the traction sigma_rtheta vanishes on r = a and r = b to
    round-off; V'' + V'/r - V/r^2 + beta^2 V = 0 inside (finite differences of the
    returned profile); T(0,1) is the rigid twist u_theta = r / b; c_e = c_g to 1e-10 and
    kinetic = potential energy, by quadrature over the wall."""
    from pochhammer._pipe import torsional_energy_velocity_dimensionless

    p = _pipe(eta)
    f = 1.2 * ph.cutoff_frequencies(p, 3, family="torsional")[-1]
    m = ph.modes_at(p, f, family="torsional")
    assert len(m) >= 4
    b, cs = p.outer_radius, p.c_s
    ce = m.energy_velocity
    np.testing.assert_allclose(ce, m.group_velocity, rtol=1e-10, atol=1e-10 * cs)
    for i in range(len(m)):
        s = m.mode_shape(i)
        assert s.r[0] == p.inner_radius and s.r[-1] == b
        assert s.traction_residual <= 1e-12
        assert np.max(np.abs(s.u_theta)) == pytest.approx(1.0) and not s.u_r.any() and not s.u_z.any()
        if m.mode[i] == 1:
            np.testing.assert_allclose(s.u_theta, s.r / b, rtol=1e-14)
            continue
        beta2 = (2 * np.pi * f / cs) ** 2 - m.wavenumber[i] ** 2
        h = 1e-4 * (b - p.inner_radius)
        r = np.linspace(p.inner_radius + 10 * h, b - 10 * h, 7)
        # one call, so one normalisation for the whole stencil
        vm, v0, vp = m.mode_shape(i, np.concatenate([r - h, r, r + h])).u_theta.reshape(3, -1)
        res = (vp - 2 * v0 + vm) / h ** 2 + (vp - vm) / (2 * h * r) - v0 / r ** 2 + beta2 * v0
        assert np.max(np.abs(res)) <= 1e-5 * beta2
        x = m.wavenumber[i] * b
        w = 2 * np.pi * f * b / cs
        assert torsional_energy_velocity_dimensionless(x, w, eta)[1] == pytest.approx(1.0, abs=1e-10)
