"""The integrator against exact solutions of the linear chain."""

import math

import numpy as np
import pytest

import dem
from pochhammer import knak2022
from signals import tone_burst

K_N, MASS, D = 1.0e6, 1.0e-2, 0.01
FREQ = 2.0e3  # Hz, well below omega_max / 2 pi = 2 sqrt(K/m) / 2 pi ~ 3.2 kHz


def chain(n, sensors, excitations=()):
    p = dem.Particles(np.arange(n) * D, np.full(n, 0.52 * D), np.full(n, MASS))
    return dem.Scene(p, dem.NearestNeighbours(1.5 * D), dem.NormalSpring(stiffness=K_N),
                     effects=(dem.OverlapRemoval(),), excitations=excitations, sensors=sensors)


def burst_integrals(f, cycles=5):
    """Integrals of the tone burst against cos, sin, 1 and t (Gauss-Legendre, 2000 nodes:
    exact to round-off for this smooth integrand)."""
    T = cycles / f
    x, wq = np.polynomial.legendre.leggauss(2000)
    t = 0.5 * T * (x + 1)
    w = 0.5 * T * wq
    s = tone_burst(t, f, cycles=cycles)

    def integrals(om):
        om = np.atleast_1d(om)[None, :]
        return ((w * s)[:, None] * np.cos(om * t[:, None])).sum(0), \
               ((w * s)[:, None] * np.sin(om * t[:, None])).sum(0), (w * s).sum(), (w * s * t).sum()
    return integrals


def test_critical_timestep_is_the_free_chain_closed_form():
    n = 30
    scene = chain(n, (dem.Sensor(n - 1),))
    w_max = 2 * math.sqrt(K_N / MASS) * math.sin((n - 1) * math.pi / (2 * n))
    assert dem.critical_timestep(scene) == pytest.approx(2 / w_max, rel=1e-12)


def test_signal_error_against_modal_solution_falls_as_dt_squared():
    n = 40
    base = chain(n, (dem.Sensor(n - 1, "velocity"),))
    limit = dem.critical_timestep(base)
    T = 5 / FREQ
    duration = 4 * T
    errs = []
    for frac in (1 / 8, 1 / 16, 1 / 32):
        dt = frac * limit
        scene = base.with_(excitations=(dem.tone_burst_force(0, FREQ, dt),))
        res = dem.simulate(scene, duration=duration, dt=dt)
        after = res.times > T * 1.01
        _, v = dem.modal_response(scene, 0, n - 1, res.times[after], burst_integrals(FREQ))
        errs.append(np.max(np.abs(res.signal(0)[after] - v)) / np.max(np.abs(v)))
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.1)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.1)
    # and its size is that of leapfrog's leading phase error w t (w dt)^2 / 24
    w = 2 * math.pi * FREQ
    predicted = w * duration * (w * limit / 32) ** 2 / 24
    assert 0.2 * predicted < errs[2] < 2 * predicted


def test_infinite_chain_dispersion_recovered_from_signals():
    """Between two sensors of a long chain (before any echo) the transfer function of a
    right-going wave is exp(-i k dx), with the leapfrog chain's exact discrete relation
    (2/dt) sin(w dt/2) = 2 sqrt(K/m) sin(k d/2)."""
    n = 1400
    a, b = 300, 500
    scene = chain(n, (dem.Sensor(a, "velocity"), dem.Sensor(b, "velocity")))
    dt = 0.25 * dem.critical_timestep(scene)
    scene = scene.with_(excitations=(dem.tone_burst_force(0, FREQ, dt, cycles=8),))
    c0 = D * math.sqrt(K_N / MASS)
    duration = (b + 0.9 * (2 * n - 2 * b)) * D / c0 * 0.9  # well before the far-end echo
    res = dem.simulate(scene, duration=duration, dt=dt)
    xa, xb = res.signal(0), res.signal(1)
    freqs = np.fft.rfftfreq(xa.size, dt)
    Xa, Xb = np.fft.rfft(xa), np.fft.rfft(xb)
    for f in (0.8 * FREQ, FREQ, 1.2 * FREQ):
        i = int(round(f / freqs[1]))
        om = 2 * math.pi * freqs[i]
        k_exact = 2 / D * math.asin((2 / dt) * math.sin(om * dt / 2) / (2 * math.sqrt(K_N / MASS)))
        phase = -np.angle(Xb[i] / Xa[i])  # = k (b - a) D mod 2 pi
        k_meas = (phase + 2 * math.pi * round((k_exact * (b - a) * D - phase) / (2 * math.pi))) / ((b - a) * D)
        assert k_meas == pytest.approx(k_exact, rel=1e-4)


def test_energy_is_conserved_without_damping_over_many_transits():
    n = 191
    sens = tuple(dem.Sensor(i, q) for q in ("displacement", "velocity") for i in range(n))
    scene = chain(n, sens)
    dt = 0.1 * dem.critical_timestep(scene)
    scene = scene.with_(excitations=(dem.tone_burst_force(0, FREQ, dt),))
    res = dem.simulate(scene, duration=1.5e-3 * 40, dt=dt, record_every=50)
    u, v = res.data[:, :n], res.data[:, n:]
    g = K_N * np.diff(u, axis=1)
    ku = np.pad(g, ((0, 0), (1, 0))) - np.pad(g, ((0, 0), (0, 1)))  # K u
    energy = 0.5 * MASS * (v ** 2).sum(1) + 0.5 * (u * ku).sum(1)
    # velocity Verlet conserves this modified energy of a linear system exactly
    shadow = energy - dt ** 2 / 8 * (ku ** 2).sum(1) / MASS
    after = res.times > 5 / FREQ + dt
    e, sh = energy[after], shadow[after]
    assert (sh.max() - sh.min()) / sh.mean() < 1e-11  # conserved to round-off: no drift
    # the energy itself only oscillates, within the O((w_max dt)^2 / 4) of the modified form
    w_max = 2 * math.sqrt(K_N / MASS)
    assert (e.max() - e.min()) / e.mean() < (w_max * dt) ** 2 / 4


def test_convolution_with_impulse_response_equals_direct_simulation():
    n = 60
    scene = chain(n, (dem.Sensor(n - 1, "displacement"), dem.Sensor(n - 1, "velocity"),
                      dem.Sensor(n // 2, "acceleration")))
    dt = 0.5 * dem.critical_timestep(scene)
    steps = 4000
    h0, h = dem.impulse_responses(scene, 0, steps=steps, dt=dt)
    rng = np.random.default_rng(5)
    forces = rng.normal(size=(steps + 1, 3))  # arbitrary force sequences, nonzero at step 0
    conv = dem.linear_response(h0, h, forces)
    for r in range(3):
        hist = dem.ForceHistory(0, np.arange(steps + 1) * dt, forces[:, r])
        direct = dem.simulate(scene.with_(excitations=(hist,)), duration=steps * dt, dt=dt)
        for k in range(3):
            ref = direct.signal(k)
            assert np.max(np.abs(conv[r][:, k] - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_study_scene_conserves_energy_over_the_studys_1p5_ms():
    from pochhammer import PAPER_ROD

    s = 1.03
    scene = dem.study_row(PAPER_ROD, s, length=knak2022.LENGTH, contact_modulus=knak2022.PUBLISHED_CONTACT_MODULUS[s])
    n = scene.particles.count
    m, kn, dt = scene.particles.masses[0], scene.stiffness[0], 5e-8
    sens = tuple(dem.Sensor(i, q) for q in ("displacement", "velocity") for i in range(n))
    scene = scene.with_(sensors=sens, excitations=(dem.tone_burst_force(0, 100e3, dt),))
    res = dem.simulate(scene, duration=1.5e-3, dt=dt, record_every=100)
    u, v = res.data[:, :n], res.data[:, n:]
    g = kn * np.diff(u, axis=1)
    ku = np.pad(g, ((0, 0), (1, 0))) - np.pad(g, ((0, 0), (0, 1)))
    shadow = 0.5 * m * (v ** 2).sum(1) + 0.5 * (u * ku).sum(1) - dt ** 2 / 8 * (ku ** 2).sum(1) / m
    after = res.times > 5 / 100e3 + dt
    sh = shadow[after]
    assert (sh.max() - sh.min()) / sh.mean() < 1e-10


def test_modal_propagator_is_exact_but_for_force_interpolation():
    """modal_signals has no stability limit and no phase error: its error against the exact
    continuous solution is the linear interpolation of the force, O(dt^2), even at steps
    far above Verlet's limit."""
    n = 40
    scene = chain(n, (dem.Sensor(n - 1, "velocity"),))
    limit = dem.critical_timestep(scene)
    T = 5 / FREQ
    errs = []
    for frac in (2.0, 1.0, 0.5, 0.25):  # from twice the Verlet limit down
        dt = frac * limit
        t = np.arange(int(4 * T / dt) + 1) * dt
        u, v = dem.modal_signals(scene, 0, n - 1, tone_burst(t, FREQ), dt)
        after = t > 1.01 * T
        u_ref, v_ref = dem.modal_response(scene, 0, n - 1, t[after], burst_integrals(FREQ))
        errs.append(np.max(np.abs(v[after] - v_ref)) / np.max(np.abs(v_ref)))
    assert errs[0] < 0.5  # stable and close at twice Verlet's limit, where Verlet explodes
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.1)
    assert errs[2] / errs[3] == pytest.approx(4.0, rel=0.1)


def test_modal_propagator_is_exact_for_a_piecewise_linear_force():
    """A force that is linear between samples is propagated exactly: halving dt with the
    same piecewise-linear force (midpoints interpolated) changes nothing but round-off."""
    n = 20
    scene = chain(n, (dem.Sensor(n - 1),))
    dt = 0.7 * dem.critical_timestep(scene)
    rng = np.random.default_rng(2)
    f = np.concatenate([[0.0], rng.normal(size=200)])
    u1, v1 = dem.modal_signals(scene, 0, n - 1, f, dt)
    fine = np.interp(np.arange(2 * f.size - 1) * dt / 2, np.arange(f.size) * dt, f)
    u2, v2 = dem.modal_signals(scene, 0, n - 1, fine, dt / 2)
    assert np.max(np.abs(u2[::2] - u1)) <= 1e-10 * np.max(np.abs(u1))
    assert np.max(np.abs(v2[::2] - v1)) <= 1e-10 * np.max(np.abs(v1))


def test_modal_signals_bad_input():
    scene = chain(10, (dem.Sensor(9),))
    with pytest.raises(ValueError, match="sensor_particle"):
        dem.modal_signals(scene, 0, 10, np.zeros(5), 1e-6)
    with pytest.raises(ValueError, match="forces"):
        dem.modal_signals(scene, 0, 9, np.zeros((5, 2)), 1e-6)
    with pytest.raises(ValueError, match="dt"):
        dem.modal_signals(scene, 0, 9, np.zeros(5), 0.0)
    shear = scene.with_(effects=(dem.OverlapRemoval(), dem.ShearSpring(0.2)))
    with pytest.raises(ValueError, match="linear scene"):
        dem.modal_signals(shear, 0, 9, np.zeros(5), 1e-6)


def test_simulate_modal_matches_modal_signals_and_checks_its_scene():
    import dem
    import pochhammer as ph

    scene = dem.study_row(ph.PAPER_ROD, 1.05, contact_stiffness=3e9, length=0.3)
    n = scene.particles.count
    sc = scene.with_(excitations=(dem.tone_burst_force(0, 1e5, 2e-7),))
    res = dem.simulate_modal(sc, duration=2e-4, dt=2e-7)
    f = sc.excitations[0].sampled(2e-7, res.steps)
    u, v = dem.modal_signals(sc, 0, n - 1, f, 2e-7)
    assert res.kernel == "modal" and np.array_equal(res.signal(0), u) and np.array_equal(res.signal(1), v)
    with pytest.raises(ValueError, match="exactly one axial force"):
        dem.simulate_modal(scene, duration=1e-4, dt=1e-7)
    with pytest.raises(ValueError, match="GiB"):
        dem.simulate_modal(sc, duration=1e3, dt=2e-7)


def test_simulate_modal_refuses_to_return_non_finite_signals():
    import dem
    import pochhammer as ph

    scene = dem.study_row(ph.PAPER_ROD, 1.05, contact_stiffness=3e9, length=0.3)
    sc = scene.with_(excitations=(dem.tone_burst_force(0, 1e5, 2e-7, amplitude=1e308),))
    with pytest.raises(dem.DEMError, match="non-finite"):
        dem.simulate_modal(sc, duration=1e-4, dt=2e-7)


def _general_kernel(scene, fext, exc_p, dt, steps, every, contacts=slice(None)):
    """The general pair kernel (axial_linear) on the scene's contacts, in the order
    ``contacts`` picks (reversed, it cannot take the fused path's order): (its sensor
    samples, its status, the contacts' offsets K_n (overlap_0 - u_int))."""
    from dem import _kernels as K
    from dem._simulation import _sensor_arrays

    p = scene.particles
    pi = np.ascontiguousarray(scene.pairs[contacts, 0])
    pj = np.ascontiguousarray(scene.pairs[contacts, 1])
    k = np.ascontiguousarray(scene.stiffness[contacts])
    off = k * (p.radii[pi] + p.radii[pj] - (p.positions[pj] - p.positions[pi])
               - scene.initial_overlap[contacts])
    sp, sq, _ = _sensor_arrays(scene.sensors)
    out = np.zeros((steps // every + 1, sp.size))
    status = K.axial_linear(1.0 / p.masses, pi, pj, k, off, exc_p, fext, dt, steps, every, sp, sq, out)
    return out, status, off


def test_fused_chain_kernel_is_bit_identical_to_the_general_pair_kernel():
    """The nearest-neighbour chain runs in a fused kernel; the general pair kernel run on
    the same contacts (given in reverse order, so it cannot take the fused path) must give
    the same bits: the fused kernel keeps the arithmetic and its order."""
    import pochhammer as ph
    from dem._simulation import _excitation_arrays, _run

    rod = ph.PAPER_ROD
    scene = dem.study_row(rod, 1.03, length=0.3, contact_stiffness=3.2e9,
                          excitations=(dem.tone_burst_force(0, 1e5, 5e-8),),
                          sensors=(dem.Sensor(20, "displacement"), dem.Sensor(57, "velocity"),
                                   dem.Sensor(0, "contact_force"), dem.Sensor(30, "acceleration")))
    steps, dt = 4000, 5e-8
    fext, exc_p, _ = _excitation_arrays(scene, dt, steps)
    fused, kernel, _ = _run(scene, fext, exc_p, np.zeros(1, dtype=np.int64), dt, steps, 3)
    out, status, _ = _general_kernel(scene, fext, exc_p, dt, steps, 3, slice(None, None, -1))
    assert status == 0
    assert kernel == "axial-linear" and np.abs(fused).max() > 0
    # reversed contacts add the two forces on a particle in the other order: the same
    # numbers to round-off (not bits); in the original order the bits agree
    np.testing.assert_allclose(out, fused, rtol=1e-12, atol=1e-12 * np.abs(fused).max())
    out2, _, _ = _general_kernel(scene, fext, exc_p, dt, steps, 3)
    assert np.array_equal(out2, fused)


def test_two_forces_on_one_particle_add_in_the_fused_chain_kernel():
    """Two excitations on one particle (and one on another) must both act. The fused chain
    kernel kept only the last force on a particle (the general kernel adds them): its
    signals were 62 % off. Truth: the general pair kernel on the same scene, the same
    numbers, every sensor kind, recorded every step and every third."""
    import pochhammer as ph
    from dem._simulation import _excitation_arrays, _run

    scene = dem.study_row(ph.PAPER_ROD, 1.03, length=0.3, contact_stiffness=3.2e9,
                          excitations=(dem.tone_burst_force(0, 1e5, 5e-8), dem.tone_burst_force(12, 1.2e5, 5e-8),
                                       dem.tone_burst_force(0, 7e4, 5e-8)),
                          sensors=(dem.Sensor(20, "displacement"), dem.Sensor(57, "velocity"),
                                   dem.Sensor(0, "acceleration"), dem.Sensor(0, "velocity"),
                                   dem.Sensor(12, "contact_force")))
    steps, dt = 3000, 5e-8
    fext, exc_p, _ = _excitation_arrays(scene, dt, steps)
    for every in (1, 3):
        fused, kernel, _ = _run(scene, fext, exc_p, np.zeros(3, dtype=np.int64), dt, steps, every)
        general, status, _ = _general_kernel(scene, fext, exc_p, dt, steps, every)
        assert status == 0
        assert scene.is_nearest_chain and np.abs(fused).max() > 0
        assert np.array_equal(general, fused)


def test_fused_chain_kernel_with_initial_overlaps_matches_the_general_kernel():
    """Without OverlapRemoval the chain starts compressed (every contact has an offset);
    the fused kernel's pass without offsets must not be taken then. Truth: the general
    pair kernel, the same numbers."""
    from dem._simulation import _excitation_arrays, _run

    n = 40
    x = np.arange(n) * 0.0095  # radii 0.005: every neighbour overlaps by 0.5 mm
    scene = dem.Scene(dem.Particles(x, np.full(n, 0.005), np.full(n, 0.01)), dem.NearestNeighbours(0.012),
                      dem.NormalSpring(stiffness=1e7),
                      excitations=(dem.tone_burst_force(0, 1e5, 5e-8),),
                      sensors=(dem.Sensor(n - 1, "displacement"), dem.Sensor(5, "contact_force")))
    assert scene.is_linear and scene.is_nearest_chain
    steps, dt = 2000, 5e-8
    fext, exc_p, _ = _excitation_arrays(scene, dt, steps)
    fused, kernel, _ = _run(scene, fext, exc_p, np.zeros(1, dtype=np.int64), dt, steps, 1)
    general, _, off = _general_kernel(scene, fext, exc_p, dt, steps, 1)
    assert np.all(off > 0)
    assert kernel == "axial-linear" and np.abs(fused[:, 0]).max() > 0
    assert np.array_equal(general, fused)
