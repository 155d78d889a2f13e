"""Reliability: hard DEM cases, determinism, nothing half-written."""

import math

import numpy as np
import pytest

import dem
from pochhammer import knak2022
import pochhammer as ph
from pochhammer import study as rp

ROD = ph.PAPER_ROD


def _row(s=1.03):
    return dem.study_row(ROD, s, length=knak2022.LENGTH, contact_modulus=knak2022.PUBLISHED_CONTACT_MODULUS[s])


def test_a_burst_above_the_chain_cutoff_does_not_propagate():
    """Above omega_max = 2 sqrt(K_n/m) the chain carries no wave: what reaches the
    far end is only the burst's own spectral leakage below the cutoff, carried through the
    pass band, and no more than that leakage relative to a burst inside the band."""
    import signals as sg

    scene = _row()
    f_max = dem.omega_max(scene) / (2 * math.pi)
    dt, cycles = 5e-8, 50
    peak = {}
    for f in (0.5 * f_max, 1.3 * f_max):
        res = dem.simulate(scene.with_(excitations=(dem.tone_burst_force(0, f, dt, cycles=cycles),)),
                           duration=4e-4, dt=dt)
        peak[f] = np.abs(res.signal(1)).max()
    f_hi = 1.3 * f_max
    om = 2 * np.pi * np.linspace(0, f_max, 20001)
    leak = (np.abs(sg.tone_burst_spectrum(om, f_hi, cycles=cycles)).max()
            / abs(sg.tone_burst_spectrum(2 * np.pi * f_hi, f_hi, cycles=cycles)))
    assert peak[f_hi] / peak[0.5 * f_max] < leak < 1e-3


def test_largest_stable_dt_is_stable_and_just_above_it_is_refused():
    scene = _row()
    limit = dem.critical_timestep(scene)
    res = dem.simulate(scene.with_(excitations=(dem.tone_burst_force(0, 100e3, 0.999 * limit),)),
                       duration=3e-3, dt=0.999 * limit)
    assert np.all(np.isfinite(res.data)) and np.abs(res.signal(1)).max() < 1.0  # bounded
    with pytest.raises(ValueError, match="stability limit"):
        dem.simulate(scene, duration=1e-4, dt=1.0001 * limit)


def test_tracer_is_bit_identical_across_runs():
    f = np.linspace(0, 2e6, 300)
    a, b = ph.dispersion(ROD, f), ph.dispersion(ROD, f)
    for x, y in zip(a.branches, b.branches):
        assert np.array_equal(x.wavenumber, y.wavenumber)
        assert np.array_equal(x.group_velocity, y.group_velocity)


def test_dem_is_bit_identical_across_runs():
    scene = _row().with_(excitations=(dem.tone_burst_force(0, 80e3, 5e-8),))
    a = dem.simulate(scene, duration=3e-4, dt=5e-8)
    b = dem.simulate(scene, duration=3e-4, dt=5e-8)
    assert np.array_equal(a.data, b.data)


def test_failed_study_leaves_nothing_in_the_output_folder(tmp_path, monkeypatch):
    from pochhammer.study import report

    def broken(*a, **k):
        raise RuntimeError("plotting failed")

    monkeypatch.setattr(report, "write_plots", broken)
    cfg = rp.StudyConfig(spacings=(1.03,), frequencies=(80e3,), search=False, stiffness="calibrated")
    with pytest.raises(RuntimeError, match="plotting failed"):
        rp.run_study(cfg, tmp_path / "out", executor=rp.SerialExecutor())
    assert not (tmp_path / "out").exists()  # nothing written, not even the folder
    assert list(tmp_path.iterdir()) == []  # and no partial folder beside it


@pytest.mark.parametrize("call,parts", [
    (lambda: ph.Rod(radius=-2.0, density=1.0, youngs_modulus=1.0, poisson_ratio=0.3), ("radius", "-2.0", "> 0")),
    (lambda: ph.dispersion(ROD, [1e3], rtol=-1e-3), ("rtol", "-0.001", "> 0")),
    (lambda: ph.cutoff_frequencies(ROD, -3), ("count", "-3", ">= 1")),
    (lambda: dem.Damping(local=1.5), ("local", "1.5", "0 <= local < 1")),
    (lambda: dem.simulate(_row(), duration=-1.0), ("duration", "-1.0", "> 0")),
    (lambda: dem.row_geometry(ROD, 2.5, length=1.0), ("spacing_over_radius", "2.5", "< 2")),
    (lambda: __import__("signals").tone_burst([0.0], 1e5, cycles=0), ("cycles", "0", ">= 1")),
    (lambda: rp.StudyConfig(stiffness="x"), ("stiffness", "'x'", "'published'")),
])
def test_errors_name_parameter_value_and_what_is_allowed(call, parts):
    with pytest.raises(ValueError) as e:
        call()
    for part in parts:
        assert part in str(e.value), (part, str(e.value))
