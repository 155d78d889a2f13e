"""The study pipeline end to end on a short configuration."""

import csv
import json
import math

import numpy as np
import pytest

import dem
import pochhammer as ph
from pochhammer import knak2022
from pochhammer import study as st

SHORT = st.StudyConfig(spacings=(1.03, 1.15), frequencies=(60e3, 120e3), search=False)


@pytest.mark.parametrize("kw,name", [
    (dict(stiffness="guessed"), "stiffness"),
    (dict(spacings=()), "spacings"),
    (dict(spacings=(2.5,)), "spacings"),
    (dict(spacings=(1.03, 1.03)), "spacings"),
    (dict(spacings=(1.1,)), "published"),
    (dict(frequencies=(0.0,)), "frequencies"),
    (dict(dt=-1e-8), "dt"),
    (dict(duration=0.0), "duration"),
    (dict(cycles=0), "cycles"),
    (dict(cycles=2.5), "cycles"),
    (dict(cycles=True), "cycles"),
    (dict(theory_dt=1.3e-7), "whole multiple"),
    (dict(theory_dt=2e-6), "too coarse"),
    (dict(speed_margin=0.5), "speed_margin"),
    (dict(band_level=1.0), "band_level"),
    (dict(search_bracket=(1.2, 0.8)), "search_bracket"),
    (dict(search_points=2), "search_points"),
    (dict(geometric_contacts="yes"), "geometric_contacts"),
    (dict(sensitivity=(-1.5,)), "sensitivity"),
    (dict(search="yes"), "search"),
    (dict(rod="steel"), "rod"),
    (dict(length=-1.0), "length"),
])
def test_bad_configuration_is_refused(kw, name):
    with pytest.raises(ValueError, match=name):
        st.StudyConfig(**kw)


def test_defaults_are_the_papers_numbers():
    cfg = st.StudyConfig()
    assert cfg.rod == knak2022.ROD == ph.PAPER_ROD
    assert (cfg.length, cfg.spacings, cfg.frequencies, cfg.dt, cfg.duration, cfg.cycles) == (
        knak2022.LENGTH, knak2022.SPACINGS, knak2022.FREQUENCIES, knak2022.DT, knak2022.DURATION,
        knak2022.CYCLES)
    assert cfg.decimation == 4


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    result = st.run_study(SHORT, out, executor=st.SerialExecutor())
    return result, out


def test_outputs_exist_and_hold_what_the_issue_names(short_run):
    result, out = short_run
    for name in ("study.json", "properties.csv", "rss.csv", "velocities.png", "signals.png", "pcc.png"):
        assert (out / name).stat().st_size > 0
    assert not list(out.parent.glob(f".{out.name}.*"))  # nothing half-written left beside it
    data = json.loads((out / "study.json").read_text())
    assert data == json.loads(json.dumps(result.to_dict()))  # the file is the typed result
    keys = {"spacing_over_radius", "particle_count", "particle_density", "contact_stiffness",
            "contact_modulus", "youngs_modulus_dem", "stiffness_source", "frequencies_hz",
            "velocities_m_s", "rss", "rss_signal", "interaction", "youngs_modulus_end_force",
            "reference_velocities_m_s", "reference_flags", "frequencies_signal_measured"}
    models = data["models"]
    assert len(models) == 4 and all(keys <= set(m) for m in models)
    assert {"theory_group_velocity_m_s", "theory_peak_to_peak_m_s", "theory_flags", "optimum",
            "optimum_rss"} <= set(data)
    with (out / "rss.csv").open() as fh:  # one layout: a row per model, no theory row
        rows = list(csv.reader(fh))
    assert rows[0][:len(st.RSS_COLUMNS)] == list(st.RSS_COLUMNS) and len(rows) == 1 + len(models)


def test_results_are_frozen_values(short_run):
    result, _ = short_run
    m = result.models[0]
    assert isinstance(m, st.ModelResult) and isinstance(m.velocities, st.ModelVelocities)
    with pytest.raises(AttributeError):
        m.rss = 0.0


def test_rss_is_the_sum_of_squares_against_the_tracer(short_run):
    result, _ = short_run
    cg = ph.group_velocity(ph.PAPER_ROD, SHORT.frequencies)
    for m in result.models:
        v = np.asarray(m.velocities.velocities_m_s)
        assert np.all(np.isfinite(v))
        assert m.rss == pytest.approx(float(((v - cg) ** 2).sum()), rel=1e-12)
        # a calibrated row's velocities lie within a few percent of the rod's
        if m.stiffness_source == "calibrated":
            assert np.all(np.abs(v / cg - 1) < 0.08)
        assert all(-1 <= p <= 1 for p in m.pcc)


def test_rss_signal_is_against_the_extractor_on_the_theoretical_signal(short_run):
    """rss_signal: the model's velocities against the extractor run (here, afresh) on the
    rod's theoretical signal over the same travel length, its window from the tracer's
    c_g over the burst's band."""
    import signals as sg

    result, _ = short_run
    t = SHORT.theory_times
    for m in result.models:
        ref = []
        for f in SHORT.frequencies:
            x = sg.theoretical_signal(ph.PAPER_ROD, t, f, m.velocities.travel_length)
            lo, hi = sg.burst_band(f)
            band = ph.group_velocity(ph.PAPER_ROD, np.linspace(lo, hi, 65))
            window = (0.9 * band.min(), 1.1 * band.max())
            ref.append(sg.peak_to_peak_velocity(t, x, m.velocities.travel_length, speed_range=window,
                                                delay=2.5 / f, frequency=f).velocity)
        v = np.asarray(m.velocities.velocities_m_s)
        # the study's theoretical signals use one traced k(omega) table for all bursts
        assert np.allclose(m.reference_velocities_m_s, ref, rtol=1e-9, atol=0)
        assert m.rss_signal == pytest.approx(float(((v - np.asarray(ref)) ** 2).sum()), rel=1e-6)
        assert m.frequencies_signal_measured == len(SHORT.frequencies)


def test_every_model_is_measured_by_all_three_extractors(short_run):
    """Beside the peak-to-peak velocities each model carries the group-delay and ridge
    ones: the same signals, in the same windows, by sg.group_delay_velocity and
    sg.ridge_velocity; each RSS is the sum of squares against the tracer's c_g; and the
    theoretical row's group delay lies within 1 m/s of c_g, the ridge within 1 %."""
    import signals as sg

    result, out = short_run
    cfg = result.config
    cg = np.asarray(result.theory_group_velocity_m_s)
    assert np.all(np.abs(np.asarray(result.theory_group_delay_m_s) - cg) <= 1.0)
    assert np.all(np.abs(np.asarray(result.theory_ridge_m_s) - cg) <= 0.01 * cg)
    data = json.loads((out / "study.json").read_text())
    for m, d in zip(result.models, data["models"]):
        for key in ("group_delay", "ridge"):
            v = np.asarray(getattr(m, f"velocities_{key}_m_s"))
            assert v.size == len(cfg.frequencies) and np.all(np.isfinite(v))
            assert getattr(m, f"rss_{key}") == pytest.approx(float(np.sum((v - cg) ** 2)), rel=1e-12)
            assert d[f"velocities_{key}_m_s"] == list(v)
    # one model's ridge velocity, re-measured here by the public functions
    m = result.models[0]
    mv = st.model_velocities(cfg, m.spacing_over_radius, m.contact_stiffness, keep_signals=True)
    window = st.chain_window(cfg, dem.row_geometry(cfg.rod, m.spacing_over_radius, length=cfg.length),
                             m.contact_stiffness, cfg.frequencies[0], m.interaction)
    r = sg.ridge_velocity(mv.times, mv.signals[0], mv.travel_length, speed_range=window,
                          frequency=cfg.frequencies[0], cycles=cfg.cycles)
    assert r.velocity == m.velocities_ridge_m_s[0]
    with (out / "rss.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["rss_ridge_m2_s2"]) for r in rows] == [m.rss_ridge for m in result.models]


def test_calibrated_models_meet_the_rod_modulus(short_run):
    result, _ = short_run
    for m in result.models:
        if m.stiffness_source == "calibrated":
            assert m.youngs_modulus_dem == pytest.approx(ph.PAPER_ROD.youngs_modulus, rel=1e-3)


def test_process_pool_and_serial_runs_are_bit_identical(short_run):
    result, _ = short_run
    cfg = st.StudyConfig(spacings=(1.03,), frequencies=(60e3, 120e3), search=False,
                         stiffness="calibrated")
    pooled = st.run_study(cfg, None)
    serial = st.run_study(cfg, None, executor=st.SerialExecutor())
    a, b = pooled.models[0], serial.models[0]
    assert a.velocities.velocities_m_s == b.velocities.velocities_m_s
    assert a.rss == b.rss
    assert result.model(1.03, "calibrated").velocities.velocities_m_s == b.velocities.velocities_m_s


@pytest.mark.slow
def test_the_optimum_is_no_worse_than_a_dense_evaluation_around_it():
    """RSS against spacing is a sawtooth (the particle count is an integer): the optimum
    must beat every grid and refinement point, and a dense evaluation of the counts
    around it, three points inside each count's interval, written here apart from the
    search."""
    import dem
    import signals as sg

    cfg = st.StudyConfig(spacings=(1.03,), frequencies=(60e3, 100e3, 140e3), stiffness="calibrated",
                         search_points=6, sensitivity=(-0.02, 0.02))
    result = st.run_study(cfg, None, executor=st.SerialExecutor())
    assert len(result.spacing_search) == 6 and len(result.sensitivity) == 2
    opt = result.optimum
    every = result.spacing_search + result.search_refinement
    assert opt.rss_signal <= min(p.rss_signal for p in every if math.isfinite(p.rss_signal))
    assert result.optimum_rss.rss <= min(p.rss for p in every if math.isfinite(p.rss))
    assert cfg.search_bracket[0] <= opt.spacing_over_radius <= cfg.search_bracket[1]
    # the optimum's count and interval
    n = opt.particle_count
    lo, hi = cfg.length / n / ph.PAPER_ROD.radius, cfg.length / (n - 1) / ph.PAPER_ROD.radius
    assert lo < opt.spacing_over_radius <= hi
    assert dem.row_geometry(ph.PAPER_ROD, opt.spacing_over_radius, length=cfg.length).particle_count == n
    # dense: the counts n - 4 .. n + 4, each at 3 points of its interval
    cg = ph.group_velocity(ph.PAPER_ROD, np.asarray(cfg.frequencies))
    k_of = sg.l01_wavenumber_table(ph.PAPER_ROD, cfg.theory_times)
    dense = []
    for count in range(n - 4, n + 5):
        a, b = cfg.length / count / ph.PAPER_ROD.radius, cfg.length / (count - 1) / ph.PAPER_ROD.radius
        for frac in (0.05, 0.5, 1.0):
            s = a + frac * (b - a)
            kn = dem.calibrate(ph.PAPER_ROD, s, length=cfg.length).contact_stiffness
            dense.append(st.rss_at(cfg, cg, k_of, s, kn).rss_signal)
    assert opt.rss_signal <= min(dense) * (1 + 1e-12)


def test_a_search_grid_with_nothing_measurable_is_a_clear_error():
    """Too short a record for any echo: every velocity is flagged, every RSS NaN, and the
    search says so instead of failing inside min()."""
    cfg = st.StudyConfig(spacings=(1.03,), frequencies=(100e3,), stiffness="calibrated",
                         duration=4e-4, search_points=3, sensitivity=())
    with pytest.raises(st.StudyError, match="no spacing of the search grid .* measurable RSS"):
        st.run_study(cfg, None, executor=st.SerialExecutor())


def test_dask_cluster_runs_the_models_when_installed():
    distributed = pytest.importorskip("distributed")
    cfg = st.StudyConfig(spacings=(1.03,), frequencies=(60e3, 120e3), search=False,
                         stiffness="calibrated")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cl:
        ex = st.make_executor(cl.scheduler_address)
        try:
            res = st.run_study(cfg, None, executor=ex)
        finally:
            ex.shutdown()
    serial = st.run_study(cfg, None, executor=st.SerialExecutor())
    assert res.models[0].velocities.velocities_m_s == serial.models[0].velocities.velocities_m_s


def test_output_folder_rules(tmp_path, monkeypatch):
    """A folder holding the user's own files is refused before any work unless
    overwrite; a rerun replaces an earlier run's outputs as a whole (no stale file)."""
    from pochhammer.study import pipeline

    cfg = st.StudyConfig(spacings=(1.03,), frequencies=(80e3,), search=False, stiffness="calibrated")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("my own")
    with monkeypatch.context() as m:
        m.setattr(pipeline, "_model_task", lambda args: pytest.fail("work began before the check"))
        with pytest.raises(ValueError, match=r"holds \['notes.txt'\] that pochhammer did not write"):
            st.run_study(cfg, mine, executor=st.SerialExecutor())
    assert (mine / "notes.txt").read_text() == "my own"
    out = tmp_path / "out"
    st.run_study(cfg, out, executor=st.SerialExecutor())
    first = sorted(p.name for p in out.iterdir())
    assert st.MARKER in first and "study.json" in first
    (out / "stale.png").write_text("from an old version")  # not listed in the marker
    with pytest.raises(ValueError, match="stale.png"):
        st.run_study(cfg, out, executor=st.SerialExecutor())
    (out / "stale.png").unlink()
    (out / "rss_vs_spacing.png").write_text("an earlier run's plot")  # listed: replaced
    marker = (out / st.MARKER).read_text().replace('"pcc.png"', '"pcc.png", "rss_vs_spacing.png"')
    (out / st.MARKER).write_text(marker)
    st.run_study(cfg, out, executor=st.SerialExecutor())
    assert sorted(p.name for p in out.iterdir()) == first  # the earlier run's extra file is gone
    st.run_study(cfg, mine, executor=st.SerialExecutor(), overwrite=True)
    assert not (mine / "notes.txt").exists() and (mine / "study.json").is_file()
    with pytest.raises(ValueError, match="cannot write"):
        st.run_study(cfg, "/proc/x", executor=st.SerialExecutor())
