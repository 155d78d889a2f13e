"""The study pipeline end to end on a short configuration."""

import json
import math

import numpy as np
import pytest

import pochhammer as ph
from pochhammer import reproduce as rp

SHORT = rp.StudyConfig(spacings=(1.03, 1.15), frequencies=(60e3, 120e3), search=False)


@pytest.mark.parametrize("kw,name", [
    (dict(stiffness="guessed"), "stiffness"),
    (dict(spacings=()), "spacings"),
    (dict(spacings=(2.5,)), "spacings"),
    (dict(spacings=(1.1,)), "published"),
    (dict(frequencies=(0.0,)), "frequencies"),
])
def test_bad_configuration_is_refused(kw, name):
    with pytest.raises(ValueError, match=name):
        rp.StudyConfig(**kw)


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    result = rp.run_study(SHORT, out, executor=rp.SerialExecutor(), progress=False)
    return result, out


def test_outputs_exist_and_hold_what_the_issue_names(short_run):
    result, out = short_run
    for name in ("study.json", "properties.csv", "rss.csv", "velocities.png", "signals.png", "pcc.png"):
        assert (out / name).stat().st_size > 0
    assert not list(out.glob(".partial-*"))  # nothing half-written left behind
    data = json.loads((out / "study.json").read_text())
    keys = {"spacing_over_radius", "particle_count", "particle_density", "contact_stiffness",
            "contact_modulus", "youngs_modulus_dem", "stiffness_source", "frequencies_hz",
            "velocities_m_s", "rss"}
    models = data["models"]
    assert len(models) == 4 and all(keys <= set(m) for m in models)
    assert {"theory_group_velocity_m_s", "theory_peak_to_peak_m_s", "optimum"} <= set(data)


def test_rss_is_the_sum_of_squares_against_the_tracer(short_run):
    result, _ = short_run
    cg = ph.group_velocity(ph.PAPER_ROD, SHORT.frequencies)
    for m in result["models"]:
        v = np.asarray(m["velocities_m_s"])
        assert np.all(np.isfinite(v))
        assert m["rss"] == pytest.approx(float(((v - cg) ** 2).sum()), rel=1e-12)
        # a calibrated row's velocities lie within a few percent of the rod's
        if m["stiffness_source"] == "calibrated":
            assert np.all(np.abs(v / cg - 1) < 0.08)
        assert all(-1 <= p <= 1 for p in m["pcc"])


def test_calibrated_models_meet_the_rod_modulus(short_run):
    result, _ = short_run
    for m in result["models"]:
        if m["stiffness_source"] == "calibrated":
            assert m["youngs_modulus_dem"] == pytest.approx(ph.PAPER_ROD.youngs_modulus, rel=1e-3)


def test_process_pool_and_serial_runs_are_bit_identical(short_run):
    result, _ = short_run
    cfg = rp.StudyConfig(spacings=(1.03,), frequencies=(60e3, 120e3), search=False,
                         stiffness="calibrated")
    pooled = rp.run_study(cfg, None, progress=False)
    serial = rp.run_study(cfg, None, executor=rp.SerialExecutor(), progress=False)
    assert pooled["models"][0]["velocities_m_s"] == serial["models"][0]["velocities_m_s"]
    assert pooled["models"][0]["rss"] == serial["models"][0]["rss"]
    same = [m for m in result["models"] if m["spacing_over_radius"] == 1.03
            and m["stiffness_source"] == "calibrated"][0]
    assert same["velocities_m_s"] == serial["models"][0]["velocities_m_s"]


@pytest.mark.slow
def test_spacing_search_beats_every_grid_point(monkeypatch):
    monkeypatch.setattr(rp, "SEARCH_POINTS", 6)
    monkeypatch.setattr(rp, "SENSITIVITY", (-0.02, 0.02))
    cfg = rp.StudyConfig(spacings=(1.03,), frequencies=(60e3, 100e3, 140e3), stiffness="calibrated")
    result = rp.run_study(cfg, None, executor=rp.SerialExecutor(), progress=False)
    grid = [r["rss"] for r in result["spacing_search"] if math.isfinite(r["rss"])]
    opt = result["optimum"]
    assert opt["rss"] <= min(grid)
    assert rp.SEARCH_BRACKET[0] <= opt["spacing_over_radius"] <= rp.SEARCH_BRACKET[1]
    assert len(result["sensitivity"]) == 2


def test_dask_cluster_runs_the_models_when_installed():
    distributed = pytest.importorskip("distributed")
    cfg = rp.StudyConfig(spacings=(1.03,), frequencies=(60e3, 120e3), search=False,
                         stiffness="calibrated")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cl:
        ex = rp.make_executor(cl.scheduler_address)
        try:
            res = rp.run_study(cfg, None, executor=ex, progress=False)
        finally:
            ex.shutdown()
    serial = rp.run_study(cfg, None, executor=rp.SerialExecutor(), progress=False)
    assert res["models"][0]["velocities_m_s"] == serial["models"][0]["velocities_m_s"]
