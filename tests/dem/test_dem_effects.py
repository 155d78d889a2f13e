"""Each optional effect against a closed form; inactive effects change nothing."""

import math

import numpy as np
import pytest

import dem
from dem import _layout as L
from pochhammer import knak2022
from pochhammer import PAPER_ROD

K_N, M, R = 1.0e6, 1.0e-2, 0.01


def pair(effects, sensors, excitations=(), gap=0.0):
    p = dem.Particles(np.array([0.0, 2 * R - gap]), np.full(2, R), np.full(2, M))
    return dem.Scene(p, dem.NearestNeighbours(2.5 * R), dem.NormalSpring(stiffness=K_N),
                     effects=effects, excitations=excitations, sensors=sensors)


def test_inactive_effects_give_the_minimal_scene_signal_to_round_off():
    scene = dem.study_row(PAPER_ROD, 1.03, length=knak2022.LENGTH, contact_modulus=knak2022.PUBLISHED_CONTACT_MODULUS[1.03])
    dt = 0.5 * dem.critical_timestep(scene)
    exc = (dem.tone_burst_force(0, 100e3, dt),)
    base = dem.simulate(scene.with_(excitations=exc), duration=4e-4, dt=dt)
    # shear springs under a purely axial load, and strength limits never reached
    extra = scene.with_(excitations=exc, effects=(dem.OverlapRemoval(), dem.ShearSpring(0.3),
                                                  dem.StrengthLimits(1e12, 1e12)))
    assert extra.kernel_name == "planar-general"
    other = dem.simulate(extra, duration=4e-4, dt=dt)
    assert base.kernel == "axial-linear" and other.kernel == "planar-general"
    for k in range(2):
        a, b = base.signal(k), other.signal(k)
        assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(a))  # round-off only


def test_shear_spring_mode_frequency_is_sqrt_7ks_over_m():
    """Two spheres joined by a shear spring, free to move laterally and rotate: the one
    deforming mode has w^2 = K_s (2/m + 2R^2/I) = 7 K_s / m (I = 2/5 m R^2)."""
    ratio = 0.25
    scene = pair((dem.OverlapRemoval(), dem.ShearSpring(ratio)),
                 (dem.Sensor(1, "contact_force", "lateral"),))
    dt = 0.02 * dem.critical_timestep(scene)
    pulse = dem.ForceHistory(1, [0.0, 5 * dt, 10 * dt], [0.0, 1.0, 0.0], "lateral")
    res = dem.simulate(scene.with_(excitations=(pulse,)), duration=200 * dem.critical_timestep(scene), dt=dt)
    f = res.signal(0)[20:]
    t = res.times[20:]
    up = np.flatnonzero((f[:-1] < 0) & (f[1:] >= 0))
    tz = t[up] - f[up] * (t[up + 1] - t[up]) / (f[up + 1] - f[up])  # interpolated crossings
    period = np.mean(np.diff(tz))
    w_exact = math.sqrt(7 * ratio * K_N / M)
    w_leapfrog = 2 / dt * math.asin(w_exact * dt / 2)  # the integrator's own frequency
    assert 2 * math.pi / period == pytest.approx(w_leapfrog, rel=1e-5)
    assert dem.critical_timestep(scene) < 2 / w_exact  # the stability limit sees the mode


def test_strength_limit_breaks_at_T_R2_and_then_carries_nothing():
    T = 1.0e7  # Pa: a tensile limit of T R^2 = 1000 N
    scene = pair((dem.OverlapRemoval(), dem.StrengthLimits(cohesion=1e12, tensile=T)),
                 (dem.Sensor(1, "contact_force"),))
    dt = 0.05 * dem.critical_timestep(scene)
    ramp_t = 2000 * dt
    pull = lambda sign, p: dem.ForceHistory(p, [0.0, ramp_t], [0.0, sign * 2.0 * T * R * R])  # noqa: E731
    res = dem.simulate(scene.with_(excitations=(pull(-1, 0), pull(1, 1))), duration=ramp_t, dt=dt)
    force_on_1 = res.signal(0)  # tension pulls particle 1 back: negative
    peak = -force_on_1.min()
    assert peak == pytest.approx(T * R * R, rel=2e-3)
    i = int(np.argmin(force_on_1))
    assert np.all(force_on_1[i + 2:] == 0.0)  # broken and apart: no force


def test_friction_reaches_and_holds_the_coulomb_cap_mu_fn_in_free_dynamics():
    """A particle squeezed between two held ones (built overlap, no overlap removal, so
    F_n = K_n gap) and pushed sideways by a force ramped to 2.5 mu F_n (its two contacts
    can hold 2 mu F_n): the symmetric pair of contacts
    stops it rolling, the bonds break, and it slides. The shear force on each contact,
    read from the held particle's reaction along the actual contact normal, rises
    elastically, reaches mu F_n and stays there (Coulomb, Eqs. 10-11)."""
    mu, gap = 0.4, 1e-4
    fn = K_N * gap
    p = dem.Particles(np.array([0.0, 2 * R - gap, 2 * (2 * R - gap)]), np.full(3, R), np.full(3, M))
    sensors = (dem.Sensor(2, "contact_force"), dem.Sensor(2, "contact_force", "lateral"),
               dem.Sensor(1, "displacement"), dem.Sensor(1, "displacement", "lateral"))
    scene = dem.Scene(p, dem.NearestNeighbours(2.5 * R), dem.NormalSpring(stiffness=K_N),
                      effects=(dem.ShearSpring(0.5), dem.StrengthLimits(1e-3, 1e12),
                               dem.Friction(mu), dem.Held((0, 2))), sensors=sensors)
    dt = 0.02 * dem.critical_timestep(scene)
    n = 3000
    push = dem.ForceHistory(1, [0.0, n * dt], [0.0, 2.5 * mu * fn], "lateral")
    res = dem.simulate(scene.with_(excitations=(push,)), duration=n * dt, dt=dt)
    fx, fy, ux1, uy1 = (res.signal(k) for k in range(4))
    d0 = 2 * R - gap
    dx, dy = d0 - ux1, -uy1  # from particle 1 to particle 2 (held at its built place)
    nrm = np.hypot(dx, dy)
    # force on particle 2 (the contact's j) along the normal n (compression pushes j
    # along +n) and along the tangent t = (-n_y, n_x)
    f_n = (fx * dx + fy * dy) / nrm
    f_s = (-fx * dy + fy * dx) / nrm
    assert np.all(f_n > 0.5 * fn)  # stays in compression while it slides
    ratio = np.abs(f_s) / f_n
    assert np.all(ratio <= mu * (1 + 1e-9))  # never above the cap
    sliding = ratio > mu * (1 - 1e-9)
    assert sliding.sum() > 300  # the cap is reached, and held while the particle slides
    first = int(np.argmax(sliding))
    assert np.all(sliding[first:])
    assert ratio[first // 2] < 0.9 * mu  # below the cap before slip (elastic shear)
    assert abs(uy1[-1]) > 5 * abs(uy1[first])  # and it does slide, far past its elastic shear


def test_mass_proportional_damping_decays_as_exp_minus_alpha_t_over_2():
    alpha = 50.0
    scene = pair((dem.OverlapRemoval(), dem.Damping(mass_proportional=alpha)),
                 (dem.Sensor(1, "contact_force"),))
    dt = 0.01 * dem.critical_timestep(scene)
    kick = dem.ForceHistory(1, [0.0, 5 * dt, 10 * dt], [0.0, 10.0, 0.0])
    res = dem.simulate(scene.with_(excitations=(kick,)), duration=3000 * dt, dt=dt)
    f, t = res.signal(0), res.times
    pk = np.flatnonzero((f[1:-1] > f[:-2]) & (f[1:-1] >= f[2:])) + 1
    pk = pk[f[pk] > 0]
    rate = -np.polyfit(t[pk], np.log(f[pk]), 1)[0]
    assert rate == pytest.approx(alpha / 2, rel=2e-2)


def test_gravity_free_fall_is_exact_for_verlet():
    g = -9.81
    scene = pair((dem.OverlapRemoval(), dem.Gravity(axial=0.0, lateral=g)),
                 (dem.Sensor(0, "displacement", "lateral"), dem.Sensor(1, "velocity", "lateral")))
    res = dem.simulate(scene, duration=1e-2, dt=1e-5)
    np.testing.assert_allclose(res.signal(0), 0.5 * g * res.times ** 2, rtol=1e-9, atol=1e-18)
    np.testing.assert_allclose(res.signal(1), g * res.times, rtol=1e-9, atol=1e-18)


def test_tensile_test_meets_the_long_wave_modulus():
    for s in (0.95, 1.15):
        ec = knak2022.PUBLISHED_CONTACT_MODULUS[s]
        scene = dem.study_row(PAPER_ROD, s, length=knak2022.LENGTH, contact_modulus=ec)
        tt = dem.tensile_test(scene)
        oracle = dem.long_wave_modulus(ec * PAPER_ROD.radius, s * PAPER_ROD.radius, PAPER_ROD.radius)
        assert tt.youngs_modulus == pytest.approx(oracle, rel=1e-4)
        assert tt.strain.size == 4 and np.all(np.diff(tt.strain) > 0)
    assert scene.effect(dem.Damping) is None  # damping was added for the test only


def test_calibrate_meets_the_target_modulus():
    cal = dem.calibrate(PAPER_ROD, 1.05, length=knak2022.LENGTH)
    assert cal.youngs_modulus_dem == pytest.approx(PAPER_ROD.youngs_modulus, rel=1e-3)
    assert cal.contact_modulus == pytest.approx(cal.contact_stiffness / PAPER_ROD.radius)
    assert cal.particle_count == 187


def _params(*, cohesion, tensile, mu):
    p = np.zeros(L.N_PARAMS)
    p[L.P_COHESION], p[L.P_TENSILE], p[L.P_FRICTION] = cohesion, tensile, mu
    return p


def _contact_law_step(state, du_lat, flags, params, kn=K_N, ks=0.5 * K_N, squeeze=1e-4):
    """One call of the planar contact law for a pair squeezed by ``squeeze`` (m), with a
    prescribed lateral increment of particle 1: the law in isolation, kinematics imposed."""
    from dem._kernels import _planar_forces

    ux = np.array([0.0, -squeeze])
    state["uy"][1] += du_lat
    z = np.zeros(2)
    out = tuple(np.zeros(2) for _ in range(5))
    contacts = (np.array([0]), np.array([1]), np.array([2 * R]), np.zeros(1), np.array([kn]))
    p = params.copy()
    p[L.P_SHEAR_RATIO] = ks / kn
    _planar_forces(contacts, np.full(2, R), flags, p, (ux, state["uy"], z),
                   (z, np.array([0.0, du_lat]), z), (state["fs"], state["bonded"]), out)
    return out  # fx, fy, tq, cx, cy


def test_coulomb_friction_law_caps_shear_at_mu_fn_during_imposed_slip():
    mu = 0.3
    flags = np.array([True, True, True])
    params = _params(cohesion=1e-3, tensile=1e12, mu=mu)  # tiny cohesion: breaks on the first shear
    state = dict(uy=np.zeros(2), fs=np.zeros(1), bonded=np.ones(1, dtype=bool))
    ratio = []
    for _ in range(200):  # ks * 1e-6 m = 0.5 N of shear per step: the cap is hit near step 60
        _, _, _, cx, cy = _contact_law_step(state, 1e-6, flags, params)
        dx, dy = 2 * R - 1e-4, state["uy"][1]
        n = np.array([dx, dy]) / np.hypot(dx, dy)
        f1 = np.array([cx[1], cy[1]])  # contact force on particle 1
        fn, fs = f1 @ n, f1 @ np.array([-n[1], n[0]])
        ratio.append(abs(fs) / fn)
    assert not state["bonded"][0]
    assert np.all(np.array(ratio) <= mu * (1 + 1e-12))  # never above the Coulomb cap
    assert ratio[-1] == pytest.approx(mu, rel=1e-12)  # sliding, at the cap
    assert ratio[20] < 0.5 * mu  # and below it before slip (elastic shear)


def test_bonded_contact_breaks_when_shear_exceeds_c_r2():
    C = 1e6  # C R^2 = 100 N; ks * du = 0.5 N of shear per step
    flags = np.array([True, True, False])
    params = _params(cohesion=C, tensile=1e12, mu=0.0)
    state = dict(uy=np.zeros(2), fs=np.zeros(1), bonded=np.ones(1, dtype=bool))
    steps = 0
    while state["bonded"][0] and steps < 1000:
        _contact_law_step(state, 1e-6, flags, params)
        steps += 1
    # broken on the first step whose shear passes C R^2 = 100 N: 0.5 N per step -> step 201
    assert steps == 201
    assert state["fs"][0] == 0.0  # broken without friction: no shear is carried
