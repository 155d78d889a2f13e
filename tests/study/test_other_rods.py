"""The study for rods other than the paper's: from the library and the command line."""

import json
import math

import numpy as np
import pytest

import pochhammer as ph
from pochhammer.cli import main
from pochhammer.study import StudyConfig, run_study, theory_velocities

ALUMINIUM = ph.Rod(radius=0.01, density=2700.0, youngs_modulus=70e9, poisson_ratio=0.33)
RODS = {
    "aluminium": ALUMINIUM,
    "brass": ph.Rod(radius=0.008, density=8500.0, youngs_modulus=100e9, poisson_ratio=0.34),
    "glass": ph.Rod(radius=0.006, density=2500.0, youngs_modulus=70e9, poisson_ratio=0.22),
    "thin steel": ph.Rod(radius=0.002, density=7850.0, youngs_modulus=200e9, poisson_ratio=0.29),
    "thick steel": ph.Rod(radius=0.02, density=7850.0, youngs_modulus=200e9, poisson_ratio=0.29),
}


def test_published_stiffness_is_refused_for_another_rod():
    for stiffness in ("published", "both"):
        with pytest.raises(ValueError, match="only the calibrated stiffness applies"):
            StudyConfig(rod=ALUMINIUM, stiffness=stiffness)
    StudyConfig(rod=ALUMINIUM, stiffness="calibrated")  # fine


def test_cli_reproduce_takes_a_rod_and_the_simulation(tmp_path, capsys):
    out = tmp_path / "al"
    assert main(["reproduce", "--radius", "0.01", "--density", "2700", "--youngs-modulus", "70e9",
                 "--poisson-ratio", "0.33", "--length", "0.8", "--dt", "4e-8", "--duration",
                 "1.2e-3", "--cycles", "4", "--spacings", "1.03", "--frequencies", "60e3",
                 "--no-search", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "only the calibrated stiffness applies" in printed
    d = json.loads((out / "study.json").read_text())
    assert d["rod"]["radius_m"] == 0.01 and d["rod"]["length_m"] == 0.8 and d["cycles"] == 4
    assert d["dt_s"] == 4e-8 and d["duration_s"] == 1.2e-3
    assert [m["stiffness_source"] for m in d["models"]] == ["calibrated"]
    assert main(["reproduce", "--radius", "0.01", "--stiffness", "published",
                 "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "calibrated" in err


@pytest.mark.slow
@pytest.mark.parametrize("name", list(RODS))
def test_theory_velocities_are_near_the_group_velocity_or_flagged(name):
    """The extractor on the theoretical signal of a strongly dispersive rod: every number
    it reports is within 10 % of the tracer's L(0,1) group velocity, or NaN (flagged)."""
    import signals as sg

    from pochhammer.progress import Progress

    rod = RODS[name]
    cfg = StudyConfig(rod=rod, stiffness="calibrated", search=False)
    k_of = sg.l01_wavenumber_table(rod, cfg.theory_times)
    with Progress(len(cfg.frequencies), "t", enabled=False) as prog:
        v = np.asarray(theory_velocities(cfg, k_of, prog))
    cg = ph.group_velocity(rod, np.asarray(cfg.frequencies))
    ok = np.isfinite(v)
    assert np.all(np.abs(v[ok] - cg[ok]) <= 0.1 * cg[ok]), (name, v, cg)


def test_study_runs_for_another_rod_from_the_library():
    cfg = StudyConfig(rod=ALUMINIUM, stiffness="calibrated", spacings=(1.03,),
                      frequencies=(60e3, 80e3), search=False)
    res = run_study(cfg)
    m = res.models[0]
    assert m.stiffness_source == "calibrated" and math.isfinite(m.rss)


def test_cli_simulate_refuses_the_published_stiffness_for_another_rod(capsys):
    assert main(["simulate", "--radius", "0.01", "--stiffness", "published"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "only the calibrated stiffness applies" in err
