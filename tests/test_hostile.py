"""The permanent regression set of hostile input: each case is the exact input an
independent fuzz of the package found answered wrongly, crashed or coerced, the outcome
it must have now, and where the truth comes from.

The numerical cases against mpmath live beside the tracer's tests
(tests/pochhammer/test_nu_crossings.py: the silent wrong root near nu = 0;
tests/pochhammer/test_negative_poisson.py: nu <= -0.8).
"""

import math
import warnings

import numpy as np
import pytest

import dem
import pochhammer as ph
import signals as sg
from pochhammer import knak2022

ROD = ph.PAPER_ROD


def _row(**kw):
    return dem.study_row(ROD, 1.03, length=1.0,
                         contact_modulus=knak2022.PUBLISHED_CONTACT_MODULUS[1.03], **kw)


@pytest.mark.parametrize("f", [1e-300, 5e-324, 1e-100])
def test_vanishing_frequency_is_the_bar_limit(f):
    """Was ZeroDivisionError (1e-300) and c_g off by 1.7e-9 (1e-100): the products of the
    determinant's terms underflow. Truth: Rayleigh-Love, c -> c_0 (closed form)."""
    m = ph.modes_at(ROD, f)
    assert m.label == ("L(0,1)",) and m.converged.all()
    assert m.phase_velocity[0] == pytest.approx(ROD.c_bar, rel=1e-15)
    assert m.group_velocity[0] == pytest.approx(ROD.c_bar, rel=1e-15)


@pytest.mark.parametrize("f", [1e12, 1e9, 2e8])
def test_a_frequency_too_high_to_trace_is_refused_up_front_with_the_numbers(f):
    """Was 94 s then MemoryError (28.5 GiB) at 1e12 Hz. Truth: the branch count grows like
    omega a/c_s and the trace's memory like its square; the limit is MEMORY_LIMIT."""
    with pytest.raises(ValueError, match=r"frequencies reach omega a/c_s = .* GiB, above the limit"):
        ph.modes_at(ROD, f)


def test_extreme_scales_are_answered_or_refused_naming_the_parameter():
    big = ph.Rod(radius=1e300, density=1.0, youngs_modulus=1e11, poisson_ratio=0.3)  # was OverflowError
    assert ph.modes_at(big, 1e-300).converged.all()
    with pytest.raises(ValueError, match="frequencies contains 10000000000.0 Hz.*overflows a double"):
        ph.modes_at(big, 1e10)
    with pytest.raises(ValueError, match="youngs_modulus=.*density=1e-300.*c_s = inf"):
        ph.Rod(radius=1.0, density=1e-300, youngs_modulus=2e11, poisson_ratio=0.3)  # was c_s = inf
    with pytest.raises(ValueError, match="c_s = 0.0"):
        ph.Rod(radius=1.0, density=1e300, youngs_modulus=1e-300, poisson_ratio=0.3)


@pytest.mark.parametrize("call,name", [
    (lambda: ph.Rod(radius="5e-3", density=7800.0, youngs_modulus=2e11, poisson_ratio=0.3), "radius"),
    (lambda: ph.Rod(radius=5e-3, density=True, youngs_modulus=2e11, poisson_ratio=0.3), "density"),
    (lambda: ph.Rod(radius=5e-3, density=7800.0, youngs_modulus=None, poisson_ratio=0.3), "youngs_modulus"),
    (lambda: ph.Rod(radius=5e-3, density=7800.0, youngs_modulus=2e11, poisson_ratio=0.3 + 0j), "poisson_ratio"),
    (lambda: ph.modes_at(ROD, "1e5"), "frequency"),
    (lambda: ph.modes_at(ROD, 1e5 + 1j), "frequency"),
    (lambda: ph.modes_at(ROD, True), "frequency"),
    (lambda: ph.dispersion(ROD, [1e5 + 1j]), "frequencies"),
    (lambda: ph.dispersion(ROD, ["1e5"]), "frequencies"),
    (lambda: ph.dispersion(ROD, [True, False]), "frequencies"),
    (lambda: ph.modes_at(ROD, 1e5, rtol="1e-9"), "rtol"),
    (lambda: ph.modes_at(ROD, 1e5, precision="mpmath", dps=30.0), "dps"),
    (lambda: ph.group_velocity(ROD, [1e5], mode=1.0), "mode"),
    (lambda: ph.cutoff_frequencies(ROD, True), "count"),
    (lambda: sg.tone_burst([0.0, float("nan")], 1e5), "t"),
    (lambda: sg.tone_burst([0.0], 1e5, cycles=5.0), "cycles"),
    (lambda: dem.simulate(None, duration=1e-3), "scene"),
])
def test_one_rule_for_types_everywhere(call, name):
    """Strings, bools, complex values, None and NaN times were coerced (with a warning, or
    silently: tone_burst gave zeros at a NaN time). Now: a ValueError naming them."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning-only coercion either
        with pytest.raises(ValueError, match=name):
            call()


def test_a_run_too_long_to_hold_is_refused_before_allocating():
    """simulate(duration=1000) tried to allocate 149 GiB."""
    scene = _row().with_(excitations=(dem.tone_burst_force(0, 1e5, 5e-8),))
    with pytest.raises(ValueError, match=r"duration=1000.0 s .* GiB, above dem's limit"):
        dem.simulate(scene, duration=1000.0)


def test_nu_zero_double_root_has_two_labels():
    """At nu = 0 exactly, where the P-wave line crosses L(0,2) (k a = 1.8412, a zero of J1'),
    the two roots coincide; they were returned with one label. Truth: rank at fixed k, one
    branch each."""
    from pochhammer._tracer import solve_roots

    w = math.sqrt(2) * 1.8411837813406593
    got = solve_roots(0.5, np.array([w]))
    assert sorted(got.mode.tolist()) == [1, 2]
    assert np.allclose(got.x, 1.8411837813406593, rtol=1e-12)


def test_noise_is_not_a_packet():
    """Gaussian noise gave a velocity with ok=True."""
    rng = np.random.default_rng(2026)
    t = np.arange(30001) * 5e-8
    for kw in ({}, dict(delay=2.5e-5, frequency=1e5)):
        r = sg.peak_to_peak_velocity(t, rng.normal(size=t.size), 1.0, speed_range=(3e3, 6e3), **kw)
        assert not r.ok and math.isnan(r.velocity) and "noise" in r.reason


def test_a_burst_the_chain_cannot_carry_gives_no_velocity():
    """A burst at 3x the chain's cutoff gave an 'ok' velocity from a signal 1000x weaker
    (leakage below the cutoff). Truth: nothing propagates above omega_max."""
    scene = _row(sensors=(dem.Sensor(190, "velocity"),))
    f = 3 * dem.omega_max(scene) / (2 * math.pi)
    sig = dem.burst_response(scene, [f], dt=5e-8, duration=1.5e-3)[0, :, 0]
    t = np.arange(sig.size) * 5e-8
    g = dem.row_geometry(ROD, 1.03, length=1.0)
    c = g.spacing * math.sqrt(scene.stiffness[0] / g.particle_mass)
    r = sg.peak_to_peak_velocity(t, sig, 190 * g.spacing, speed_range=(0.6 * c, 1.3 * c),
                                 delay=2.5 / f, frequency=f)
    assert not r.ok and "centroid" in r.reason


@pytest.mark.parametrize("scale", [1e-200, 1e-300, 1e200, 1e300])
def test_pcc_rss_envelope_do_not_depend_on_the_scale(scale):
    """pcc of valid signals scaled by 1e+-200 was NaN (their squares over/underflowed)."""
    n = np.arange(400)
    a, b = np.sin(0.1 * n) * np.exp(-((n - 200) / 60.0) ** 2), np.cos(0.1 * n + 0.3)
    p = 2.0 ** round(math.log2(scale))  # an exact power of two: the answers scale exactly
    assert sg.pcc(a * p, b * p) == sg.pcc(a, b)
    assert np.array_equal(sg.envelope(a * p), sg.envelope(a) * p)
    if scale < 1:
        assert sg.rss(a * p, b * p) == pytest.approx(sg.rss(a, b) * p * p, rel=1e-15)
    assert sg.pcc(a * scale, b * scale) == pytest.approx(sg.pcc(a, b), rel=1e-12)


@pytest.mark.parametrize("args,part", [
    (["curves", "--fmax", "1e12", "--points", "2"], "GiB, above the limit"),  # was 149 s, traceback
    (["simulate", "--duration", "1e3"], "GiB, above dem's limit"),  # was no answer in 240 s
    (["reproduce", "--out", "/proc/x"], "cannot write in '/proc'"),  # was refused after 35 s
    (["bench", "tracer", "--json", "/missing/x.json"], "/missing does not exist"),
    (["curves", "--points", "1"], "--points=1 must be >= 2"),  # fmax was ignored
    (["curves", "--frequencies", "1,,2"], "empty item"),
    (["curves", "--dps", "0"], "--dps=0 must be >= 16"),
    (["reproduce", "--spacings", "1.03,1.03"], "more than once"),
    (["curves", "--radius", "nan"], "radius"),
])
def test_cli_refuses_before_any_work_in_one_line(args, part):
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-m", "pochhammer", *args], capture_output=True, text=True,
                       timeout=120)  # refused early: well before this
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2 and len(lines) == 1 and part in lines[0], p.stderr


def test_ctrl_c_during_reproduce_is_one_line_status_130_and_writes_nothing(tmp_path):
    """Ctrl-C during reproduce printed a 40-line traceback."""
    import os
    import signal
    import subprocess
    import sys
    import time

    p = subprocess.Popen([sys.executable, "-m", "pochhammer", "reproduce", "--out", str(tmp_path / "out")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(3.0)  # inside the study's work (it runs 10 s or more)
    os.killpg(p.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130 and err.strip().splitlines() == ["pochhammer reproduce: interrupted"]
    assert list(tmp_path.iterdir()) == []  # nothing written, nothing half-written


@pytest.mark.parametrize("values, bad", [
    ([1e308, 1e308, 1.0], None),            # the sum overflows; every value is finite
    ([-1e308, -1e308], None),
    ([1e308, float("inf"), -1e308], "inf"),  # the sum is NaN
    ([1.0, float("nan")], "nan"),
    ([float("inf"), float("-inf")], "inf"),
])
def test_finite_check_is_elementwise_where_the_sum_overflows(values, bad):
    """as_real_array tests a finite sum first (a quarter of the time on a long record):
    values whose sum overflows must still pass, and an inf or NaN anywhere must not."""
    from pochhammer.checks import as_real_array

    if bad is None:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no overflow warning from the sum either
            np.testing.assert_array_equal(as_real_array("x", values), np.asarray(values))
    else:
        with pytest.raises(ValueError, match=f"x contains a non-finite value .*{bad}"):
            as_real_array("x", values)
