"""Mode shapes and energy velocity, checked without references: free surface, Navier's
equations at interior points (finite differences of the returned profiles, not the
package's derivatives), regularity on the axis, c_e = c_g and equipartition."""

import math

import numpy as np
import pytest

import pochhammer as ph
from pochhammer._shapes import energy_velocity_dimensionless

CASES = [  # (nu, family, order, omega a / c_s)
    (0.3, "longitudinal", 0, 1.5), (0.3, "longitudinal", 0, 9.0), (0.0, "longitudinal", 0, 6.0),
    (0.45, "longitudinal", 0, 12.0), (0.3, "torsional", 0, 9.0),
    (0.3, "flexural", 1, 0.02), (0.3, "flexural", 1, 4.0), (-0.5, "flexural", 1, 8.0),
    (0.3, "flexural", 2, 2.33), (0.25, "flexural", 3, 10.0), (0.3, "flexural", 7, 14.0),
]


def _modes(nu, family, order, w):
    rod = ph.Rod(radius=0.01, density=7800.0, youngs_modulus=200e9, poisson_ratio=nu)
    f = w * rod.c_s / (2 * math.pi * rod.radius)
    return rod, ph.modes_at(rod, f, family=family, order=order)


@pytest.mark.parametrize("nu,family,order,w", CASES)
def test_energy_velocity_is_group_velocity(nu, family, order, w):
    rod, m = _modes(nu, family, order, w)
    assert len(m) > 0
    assert np.allclose(m.energy_velocity, m.group_velocity, rtol=1e-10, atol=1e-10 * rod.c_s)
    for i in range(len(m)):
        _, tv = energy_velocity_dimensionless(family, order, m.wavenumber[i] * rod.radius, w,
                                              rod.speed_ratio_squared)
        assert abs(tv - 1) < 1e-10  # kinetic = potential energy


@pytest.mark.parametrize("nu,family,order,w", CASES)
def test_free_surface_and_navier_equations(nu, family, order, w):
    rod, m = _modes(nu, family, order, w)
    a = rod.radius
    lam = 1 / rod.speed_ratio_squared - 2  # lambda / mu
    for i in range(len(m)):
        x = m.wavenumber[i] * a
        h = 1e-3
        rho = np.arange(0.2, 0.8 + h / 2, h)
        s = m.mode_shape(i, rho * a)
        surf = m.mode_shape(i, [a])
        big = max(np.abs(getattr(s, n)).max() for n in ("sigma_rr", "sigma_rtheta", "sigma_rz",
                                                         "sigma_zz", "sigma_thetatheta", "sigma_thetaz"))
        assert big > 0
        for n in ("sigma_rr", "sigma_rtheta", "sigma_rz"):  # traction-free at r = a
            assert abs(getattr(surf, n)[0]) < 1e-11 * big, (n, getattr(surf, n)[0], big)
        U, V, W = s.u_r, s.u_theta, s.u_z

        def d(f):  # 4th-order central differences in rho
            return (f[:-4] - 8 * f[1:-3] + 8 * f[3:-1] - f[4:]) / (12 * h)

        def dd(f):
            return (-f[:-4] + 16 * f[1:-3] - 30 * f[2:-2] + 16 * f[3:-1] - f[4:]) / (12 * h * h)

        r = rho[2:-2]
        u, v, ww = U[2:-2], V[2:-2], W[2:-2]
        mm = order
        div = d(U) + u / r + mm * v / r - x * ww
        dv = dd(U) + d(U) / r - u / r**2 + mm * d(V) / r - mm * v / r**2 - x * d(W)  # div'
        R = dd(U) + d(U) / r - (mm * mm + 1) * u / r**2 - 2 * mm * v / r**2 - x * x * u + (lam + 1) * dv + w * w * u
        T = dd(V) + d(V) / r - (mm * mm + 1) * v / r**2 - 2 * mm * u / r**2 - x * x * v - (lam + 1) * (mm / r) * div + w * w * v
        Z = dd(W) + d(W) / r - mm * mm * ww / r**2 - x * x * ww + (lam + 1) * x * div + w * w * ww
        if family == "torsional":  # u_theta = V(r): no sin(m theta) coupling
            T = dd(V) + d(V) / r - v / r**2 - x * x * v + w * w * v
            R = Z = 0 * r
        scale = 1.0 + w * w + x * x
        for eq in (R, T, Z):
            assert np.max(np.abs(eq[2:-2])) < 1e-6 * scale


@pytest.mark.parametrize("nu,family,order,w", CASES)
def test_regular_on_the_axis(nu, family, order, w):
    rod, m = _modes(nu, family, order, w)
    for i in range(len(m)):
        s = m.mode_shape(i, [0.0, 1e-4 * rod.radius])
        assert np.all(np.isfinite(s.u_r)) and np.all(np.isfinite(s.sigma_rr))
        if order == 0:
            assert abs(s.u_r[0]) < 1e-14 and abs(s.u_theta[0]) < 1e-14
        elif order == 1:  # a translation u_x on the axis: u_r = -u_theta
            assert abs(s.u_r[0] + s.u_theta[0]) < 1e-12
            assert abs(s.u_z[0]) < 1e-14
        else:
            assert max(abs(s.u_r[0]), abs(s.u_theta[0]), abs(s.u_z[0])) < 1e-14


def test_normalisation_and_export():
    rod, m = _modes(0.3, "flexural", 1, 4.0)
    s = m.mode_shape(0)
    comp = np.concatenate([s.u_r, s.u_theta, s.u_z])
    assert np.max(np.abs(comp)) == pytest.approx(1.0) and comp[np.argmax(np.abs(comp))] > 0
    assert s.r[0] == 0.0 and s.r[-1] == pytest.approx(rod.radius)
    d = s.to_dict()
    assert d["label"] == m.label[0] and len(d["u_r_m"]) == s.r.size and "sigma_rz_pa" in d


def test_mode_shape_bad_input():
    rod, m = _modes(0.3, "longitudinal", 0, 3.0)
    with pytest.raises(IndexError, match="out of range"):
        m.mode_shape(len(m))
    with pytest.raises(ValueError, match="outside the rod"):
        m.mode_shape(0, [2 * rod.radius])
    with pytest.raises(ValueError, match="r"):
        m.mode_shape(0, [-1.0])


def test_plot_draws_every_profile():
    from matplotlib.figure import Figure

    _, m = _modes(0.3, "flexural", 2, 5.0)
    fig = Figure()
    lines = m.mode_shape(0).plot(fig.subplots(1, 2))
    assert len(lines) == 9
