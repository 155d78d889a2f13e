"""signals.multimode_response: every propagating mode, weighted by its excitability."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import dem
import pochhammer as ph
import signals as sg

sys.path.insert(0, str(Path(__file__).resolve().parent))
from excitation_oracle import longitudinal_modes  # noqa: E402  (collocation, no shared code)

ROD = ph.PAPER_ROD


def _burst(f0, dt, n, cycles=5, t0=0.0):
    t = np.arange(n) * dt
    return t, sg.tone_burst(t - t0, f0, cycles=cycles)


def _gauss(f0, dt, n, width_cycles=1.5):
    """A Gaussian-windowed tone starting at rest (to 1e-14), whose spectrum falls off so
    fast that max_dropped_energy can be tiny at little cost: exactness tests need that."""
    sigma = width_cycles / f0
    t = np.arange(n) * dt
    g = lambda tt: np.exp(-0.5 * ((tt - 8 * sigma) / sigma) ** 2) * np.sin(2 * np.pi * f0 * (tt - 8 * sigma))  # noqa: E731
    return t, g(t), g


def test_a_linear_torque_sends_exactly_the_saint_venant_twist_at_every_frequency():
    """T(0,1) (V = r) is the exact response to the linear shear traction of a torque, and
    the T(0,n >= 2) shapes are orthogonal to it: with a band reaching past T(0,2)'s cutoff
    (j_2,1 c_s / 2 pi a) the surface velocity is a M(t - z/c_s) / (rho c_s J), exactly."""
    fc2 = 5.135622301840683 * ROD.c_s / (2 * math.pi * ROD.radius)
    dt, n, z = 2e-8, 6000, 0.05
    t, M, g = _gauss(fc2, dt, n)
    r = sg.multimode_response(M, dt=dt, rod=ROD, distance=z, family="torsional",
                              max_dropped_energy=1e-16)
    J = 0.5 * math.pi * ROD.radius ** 4
    exact = ROD.radius * g(t - z / ROD.c_s) / (ROD.density * ROD.c_s * J)
    peak = np.max(np.abs(exact))
    assert np.max(np.abs(r.total - exact)) <= 1e-7 * peak
    assert "T(0,2)" in r.modes  # carried by the band, and not excited:
    assert np.max(np.abs(r.modes["T(0,2)"])) <= 1e-9 * peak
    # a ring of shear at the rim is not orthogonal to T(0,2): it is excited (a band above
    # its cutoff: across it, the cutoff's ringing outlasts any FFT and the call is refused)
    _, M2, _ = _gauss(1.3 * fc2, dt, n, width_cycles=4)
    rim = sg.multimode_response(M2, dt=dt, rod=ROD, distance=z, family="torsional", load="rim")
    assert np.max(np.abs(rim.modes["T(0,2)"])) > 0.1 * np.max(np.abs(rim.modes["T(0,1)"]))
    with pytest.raises(ValueError, match="before the first possible arrival"):
        sg.multimode_response(M, dt=dt, rod=ROD, distance=z, family="torsional", load="rim")


@pytest.mark.parametrize("eta", [0.3, 0.8])
def test_a_pipe_under_a_linear_torque_twists_as_saint_venant_says(eta):
    """The pipe's T(0,1) (V = r) is again the exact response to the linear shear of a
    torque, orthogonal to every T(0,n >= 2): v_theta = b M(t - z/c_s) / (rho c_s J) with
    J = pi (b^4 - a^4) / 2, with a band across T(0,2)'s cutoff."""
    b = 0.02
    pipe = ph.Pipe(inner_radius=eta * b, outer_radius=b, density=ROD.density,
                   youngs_modulus=ROD.youngs_modulus, poisson_ratio=ROD.poisson_ratio)
    fc2 = ph.cutoff_frequencies(pipe, 1, family="torsional")[0]
    dt, n, z = 1e-8, 20000, 0.05
    t, M, g = _gauss(fc2, dt, n)
    r = sg.multimode_response(M, dt=dt, rod=pipe, distance=z, family="torsional",
                              max_dropped_energy=1e-16)
    J = 0.5 * math.pi * (b ** 4 - (eta * b) ** 4)
    exact = b * g(t - z / pipe.c_s) / (pipe.density * pipe.c_s * J)
    peak = np.max(np.abs(exact))
    assert "T(0,2)" in r.modes
    assert np.max(np.abs(r.total - exact)) <= 1e-7 * peak
    assert np.max(np.abs(r.modes["T(0,2)"])) <= 1e-9 * peak


def test_leaving_out_the_top_of_the_band_costs_about_the_root_of_its_energy():
    """The default max_dropped_energy (1e-6) on a Hann burst, whose spectrum falls as
    f^-3: the error against the exact twist is about sqrt(dropped_energy) of the peak, as
    the docs say, and it shrinks with the bound."""
    dt, n, z, f0 = 2e-8, 6000, 0.05, 300e3
    t, M = _burst(f0, dt, n)
    J = 0.5 * math.pi * ROD.radius ** 4
    exact = ROD.radius * sg.tone_burst(t - z / ROD.c_s, f0) / (ROD.density * ROD.c_s * J)
    errs = []
    for e in (1e-6, 1e-8):
        r = sg.multimode_response(M, dt=dt, rod=ROD, distance=z, family="torsional",
                                  max_dropped_energy=e)
        err = np.max(np.abs(r.total - exact)) / np.max(np.abs(exact))
        assert 0.1 * math.sqrt(r.dropped_energy) < err < 3 * math.sqrt(r.dropped_energy)
        errs.append(err)
    assert errs[1] < 0.3 * errs[0]


def test_the_bar_limit_is_the_one_dimensional_wave():
    """ka ~ 0.06: v = F(t - z/c0) / (rho c0 A) at a loaded end, half of it on a section of
    an infinite rod, and strain = -v / c0. Dispersion (Rayleigh: dc/c ~ nu^2 (ka)^2 / 4)
    moves the phase by k z nu^2 (ka)^2 / 4 ~ 1e-3 rad here, so 4e-3 of the peak holds it."""
    dt, n, z, f0 = 2e-7, 6000, 0.5, 10e3
    t, F = _burst(f0, dt, n)
    A = math.pi * ROD.radius ** 2
    bar = sg.tone_burst(t - z / ROD.c_bar, f0) / (ROD.density * ROD.c_bar * A)
    end = sg.multimode_response(F, dt=dt, rod=ROD, distance=z)
    section = sg.multimode_response(F, dt=dt, rod=ROD, distance=z, end=False)
    strain = sg.multimode_response(F, dt=dt, rod=ROD, distance=z, quantity="strain")
    peak = np.max(np.abs(bar))
    assert list(end.modes) == ["L(0,1)"]
    assert np.max(np.abs(end.total - bar)) <= 4e-3 * peak
    np.testing.assert_allclose(section.total, 0.5 * end.total, rtol=0, atol=1e-14 * peak)
    assert np.max(np.abs(strain.total + bar / ROD.c_bar)) <= 4e-3 * peak / ROD.c_bar
    radial = sg.multimode_response(F, dt=dt, rod=ROD, distance=z, component="radial")
    # u_r = -nu r eps in the bar limit, so v_r ~ nu a omega / c0 v: about 0.02 v here
    assert 0 < np.max(np.abs(radial.total)) < 0.05 * peak


def test_the_bar_limit_of_a_pipe_is_the_one_dimensional_wave_of_its_wall():
    """A pipe (radius ratio 0.5) under an axial end force at k b ~ 0.06: v = F(t - z/c0) /
    (rho c0 A) with the wall's area A = pi (b^2 - a^2); Love's dispersion (nu^2 (kb)^2
    (1 + eta^2) / 4) moves the phase by about 1e-3 rad, so 5e-3 of the peak holds it."""
    b = ROD.radius
    pipe = ph.Pipe(inner_radius=0.5 * b, outer_radius=b, density=ROD.density,
                   youngs_modulus=ROD.youngs_modulus, poisson_ratio=ROD.poisson_ratio)
    dt, n, z, f0 = 2e-7, 6000, 0.5, 10e3
    t, F = _burst(f0, dt, n)
    A = math.pi * (b ** 2 - (0.5 * b) ** 2)
    bar = sg.tone_burst(t - z / pipe.c_bar, f0) / (pipe.density * pipe.c_bar * A)
    end = sg.multimode_response(F, dt=dt, rod=pipe, distance=z)
    assert list(end.modes) == ["L(0,1)"]
    assert np.max(np.abs(end.total - bar)) <= 5e-3 * np.max(np.abs(bar))


def test_below_the_first_cutoff_it_is_the_single_mode_carried_by_propagate():
    """Below L(0,2) only L(0,1) runs: the response at z2 is the one at z1 carried
    z2 - z1 along L(0,1) by propagate (the tracer's k, and nothing else added)."""
    dt, n = 5e-8, 16000
    _, F, _ = _gauss(100e3, dt, n)
    r1 = sg.multimode_response(F, dt=dt, rod=ROD, distance=0.2, max_dropped_energy=1e-16)
    r2 = sg.multimode_response(F, dt=dt, rod=ROD, distance=0.5, max_dropped_energy=1e-16)
    moved = sg.propagate(r1.total, dt=dt, geometry=ROD, distance=0.3)
    assert list(r2.modes) == ["L(0,1)"]
    assert np.max(np.abs(moved - r2.total)) <= 1e-6 * np.max(np.abs(r2.total))


@pytest.mark.parametrize("f, count", [(480e3, 3), (375e3, 3)])
def test_the_excitability_matches_an_independent_collocation_solve(f, count):
    """Each root's surface u_z per newton of a uniform section load equals the one from
    collocation eigenvectors (their own roots, shapes, stresses and quadrature):
    alpha = 2 omega I_L / (4 |P|). At 480 kHz L(0,1), L(0,2), L(0,3) propagate; at
    375 kHz L(0,1) and both roots of L(0,2)'s backward wave, whose c_g < 0 root (power
    towards -z) is launched as its mirror image: wavenumber -k, group velocity > 0."""
    ex = ph.excitation(ROD, [f], end=False)
    w = 2 * math.pi * f * ROD.radius / ROD.c_s
    modes = longitudinal_modes(ROD.speed_ratio_squared, w)
    assert len(modes) == len(ex) == count
    mu, a, om = ROD.shear_modulus, ROD.radius, 2 * math.pi * f
    assert np.all(ex.group_velocity > 0)
    for x, IL, IP, W1 in modes:
        i = int(np.argmin(np.abs(np.abs(ex.wavenumber) * a - x)))
        assert abs(abs(ex.wavenumber[i]) * a - x) <= 1e-8 * x
        s = math.copysign(1.0, IP)
        assert math.copysign(1.0, ex.wavenumber[i]) == s  # backward: launched as -k
        alpha = 2 * om * s * IL / (4 * 0.5 * om * mu * a * 2 * math.pi * abs(IP))
        u_z = alpha * s * 1j * W1  # the launched wave's u_z at the surface, m/N
        assert abs(ex.displacement[i, 2] - u_z) <= 1e-7 * abs(u_z), (ex.label[i], ex.displacement[i, 2], u_z)
    if f == 375e3:
        assert sorted(ex.label) == ["L(0,1)", "L(0,2)", "L(0,2)"] and (ex.wavenumber < 0).sum() == 1
    d = __import__("json").loads(__import__("json").dumps(ex.to_dict()))
    assert d["label"] == list(ex.label) and d["displacement_imag_m_per_n"] == ex.displacement.imag.tolist()


def test_a_burst_across_the_second_mode_onset_shows_its_packet_where_theory_says():
    """A 10-cycle 480 kHz burst (band about 384-576 kHz, across L(0,2)'s onset at its
    zero-group-velocity point, 364 kHz, and L(0,3)'s cutoff, 406 kHz): each mode's packet
    peaks at the burst's centre plus z / c_g at the frequency where that mode's part of
    the spectrum peaks, and the sum shows the slower packets after L(0,1)'s."""
    dt, n, z, f0, cycles = 2e-8, 40000, 0.3, 480e3, 10
    _, F = _burst(f0, dt, n, cycles=cycles)
    r = sg.multimode_response(F, dt=dt, rod=ROD, distance=z)
    assert {"L(0,1)", "L(0,2)", "L(0,3)"} <= set(r.modes)
    centre = 0.5 * cycles / f0
    arrivals = {}
    for lab in ("L(0,1)", "L(0,2)", "L(0,3)"):
        y = r.modes[lab]
        spec = np.abs(np.fft.rfft(y))
        fr = np.fft.rfftfreq(y.size, dt)
        fpk = fr[np.argmax(spec)]
        cg = ph.group_velocity(ROD, [fpk], int(lab[-2]))[0]
        expect = centre + z / cg
        got = r.times[np.argmax(sg.envelope(y))]
        assert abs(got - expect) <= 0.1 * cycles / f0, (lab, got, expect)
        arrivals[lab] = got
    env = sg.envelope(r.total)
    for lab, tt in arrivals.items():  # each packet stands out in the sum where it arrives
        i = int(round(tt / dt))
        assert env[i] >= 0.5 * np.max(sg.envelope(r.modes[lab])), lab
    assert min(abs(arrivals[p] - arrivals[q]) for p, q in
               (("L(0,1)", "L(0,2)"), ("L(0,1)", "L(0,3)"), ("L(0,2)", "L(0,3)"))) > 0.5 * cycles / f0
    assert r.precursor_energy <= sg.MAX_LOST_ENERGY


def test_in_the_non_dispersive_limit_it_is_the_dem_chain_of_the_same_bar():
    """A chain of masses rho A d and springs E A / d is the bar as d -> 0 (its dispersion
    (k d)^2 / 24 ~ 1e-5 here). Its exact modal solution at particle j, before the far
    end's reflection, against the rod's end response at z = (j + 1/2) d: the chain's
    first particle sits d / 2 inside the bar it stands for (its free end reflects there)."""
    d, count, dt, n, f0 = 2e-3, 1200, 2e-7, 4000, 10e3
    A = math.pi * ROD.radius ** 2
    m, K = ROD.density * A * d, ROD.youngs_modulus * A / d
    x = np.arange(count) * d
    scene = dem.Scene(dem.Particles(x, np.full(count, 0.5 * d), np.full(count, m)),
                      dem.NearestNeighbours(1.5 * d), dem.NormalSpring(stiffness=K))
    t, F = _burst(f0, dt, n)
    j = 250
    _, v_chain = dem.modal_signals(scene, 0, j, F, dt)
    r = sg.multimode_response(F, dt=dt, rod=ROD, distance=(j + 0.5) * d)
    before = t < (2 * count - j) * d / ROD.c_bar  # before the reflection comes back
    peak = np.max(np.abs(v_chain))
    assert np.max(np.abs(r.total[before] - v_chain[before])) <= 4e-3 * peak


def test_a_band_on_a_zero_group_velocity_point_is_refused_not_aliased():
    """At L(0,2)'s zero-group-velocity point (364 kHz) the energy stays near the load and
    rings for longer than any FFT window holds: the wrapped-around ringing shows before
    the first possible arrival, and the call is refused rather than returned wrong."""
    dt, n = 2e-8, 20000
    _, F = _burst(364e3, dt, n, cycles=10)
    with pytest.raises(ValueError, match="before the first possible arrival"):
        sg.multimode_response(F, dt=dt, rod=ROD, distance=0.1)
    r = sg.multimode_response(F, dt=dt, rod=ROD, distance=0.1, max_lost_energy=1.0)
    assert r.precursor_energy > sg.MAX_LOST_ENERGY  # what the refusal was about


def test_lines_near_a_cutoff_are_flagged():
    """A band on L(0,3)'s cutoff: the lines with |k| z < NEAR_CUTOFF_KZ carry more than
    max_lost_energy of the signal, so the result says it is approximate there."""
    dt, n = 2e-8, 20000
    fc3 = ph.cutoff_frequencies(ROD, 2)[1]
    _, F = _burst(fc3, dt, n, cycles=10)
    r = sg.multimode_response(F, dt=dt, rod=ROD, distance=0.1, max_lost_energy=1.0)
    assert r.near_cutoff_energy > 1e-6 and not r.ok and "cutoff" in r.reason
    far = sg.multimode_response(*_burst(100e3, dt, n)[1:], dt=dt, rod=ROD, distance=0.1)
    assert far.ok and far.near_cutoff_energy == 0.0


def test_the_result_exports_itself(tmp_path):
    """CSV through signals.Record (read back exactly) and a JSON-ready dict."""
    import json

    dt, n = 5e-8, 4000
    _, F = _burst(100e3, dt, n)
    r = sg.multimode_response(F, dt=dt, rod=ROD, distance=0.05)
    back = sg.read_csv(r.to_csv(tmp_path / "m.csv"))
    assert back.names == ("total_velocity_m_s", "L(0_1)_velocity_m_s")
    np.testing.assert_array_equal(back.data[0], r.total)
    d = json.loads(json.dumps(r.to_dict()))
    assert d["ok"] is True and d["unit"] == "m/s" and d["total"] == r.total.tolist()


def test_a_load_that_reaches_far_up_the_spectrum_is_refused_before_the_work():
    """A Gaussian pulse cut off by the record's end mid-pulse has a spectrum that falls
    slowly: it would take hundreds of thousands of (line, mode) roots. Refused at once."""
    b = 0.02
    pipe = ph.Pipe(inner_radius=0.3 * b, outer_radius=b, density=ROD.density,
                   youngs_modulus=ROD.youngs_modulus, poisson_ratio=ROD.poisson_ratio)
    fc2 = ph.cutoff_frequencies(pipe, 1, family="torsional")[0]
    _, M, _ = _gauss(fc2, 1e-8, 8000)  # the record ends before the pulse does
    with pytest.raises(ValueError, match="MAX_ROOTS"):
        sg.multimode_response(M, dt=1e-8, rod=pipe, distance=0.05, family="torsional")


@pytest.mark.parametrize("kw, match", [
    (dict(distance=0.0), "distance"),
    (dict(family="flexural", order=2), "order"),
    (dict(family="torsional", component="axial"), "component"),
    (dict(quantity="strain", component="radial"), "strain"),
    (dict(radius=1.0), "radius"),
    (dict(max_delay=1e-9), "max_delay"),
    (dict(load="sideways"), "load"),
    (dict(rod=ph.Pipe(inner_radius=0.004, outer_radius=0.005, density=7850, youngs_modulus=2e11,
                      poisson_ratio=0.3), family="torsional", radius=0.001), "radius"),
])
def test_bad_parameters_are_refused_by_name(kw, match):
    args = dict(dt=5e-8, rod=ROD, distance=0.1)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        sg.multimode_response(np.sin(np.arange(100) / 10) ** 2, **args)


def test_a_lateral_force_excites_f11_as_it_does_an_euler_bernoulli_beam():
    """At ka = 0.02 F(1,1) is the beam: a lateral force F on a section of an infinite
    beam sends w = i F e^{ikz} / (4 E I k^3) each way (plus an evanescent e^{-kz}), so
    |v| = omega / (4 E I k^3) per newton, k^4 = rho A omega^2 / (E I). The shear and
    rotary-inertia corrections are of order 4 (k a / 2)^2 (1 + E / kappa G) ~ 2e-3."""
    a = ROD.radius
    A, inertia = math.pi * a * a, math.pi * a ** 4 / 4
    k = 0.02 / a
    om = k * k * math.sqrt(ROD.youngs_modulus * inertia / (ROD.density * A))
    ex = ph.excitation(ROD, [om / (2 * math.pi)], family="flexural", order=1, end=False)
    got = {lab: -1j * om * ex.displacement[i, 0] for i, lab in enumerate(ex.label)}
    assert list(got) == ["F(1,1)"]
    beam = om / (4 * ROD.youngs_modulus * inertia * k ** 3)
    assert abs(abs(got["F(1,1)"]) / beam - 1) <= 5e-3


@pytest.mark.parametrize("kb", [0.02, 0.005])
@pytest.mark.parametrize("eta", [0.3, 0.7])
def test_a_lateral_force_excites_a_pipes_f11_as_it_does_an_euler_bernoulli_beam(eta, kb):
    """The same for a pipe, with A = pi (b^2 - a^2) and I = pi (b^4 - a^4) / 4, at k b
    where F(1,1)'s double-precision profile is not trusted (computed in mpmath; at
    k b = 0.005 the double one left a traction of 1e-7 and was refused). The corrections,
    of order 4 (k b / 2)^2 (1 + E / kappa G) with kappa about 0.5, are below 12.5 (k b)^2."""
    b = ROD.radius
    pipe = ph.Pipe(eta * b, b, ROD.density, ROD.youngs_modulus, ROD.poisson_ratio)
    A, inertia = math.pi * b * b * (1 - eta ** 2), math.pi * b ** 4 * (1 - eta ** 4) / 4
    k = kb / b
    om = k * k * math.sqrt(ROD.youngs_modulus * inertia / (ROD.density * A))
    ex = ph.excitation(pipe, [om / (2 * math.pi)], family="flexural", order=1, end=False)
    got = {lab: -1j * om * ex.displacement[i, 0] for i, lab in enumerate(ex.label)}
    assert list(got) == ["F(1,1)"]
    beam = om / (4 * ROD.youngs_modulus * inertia * k ** 3)
    assert abs(abs(got["F(1,1)"]) / beam - 1) <= 12.5 * kb * kb
