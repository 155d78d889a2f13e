"""The benchmarks run end to end (their quick mode) and say what they measured: a smoke
test, so that a benchmark the docs quote cannot silently break. Timings are never
asserted (speed is measured by the benchmarks themselves)."""

import json

import pytest

from pochhammer.bench import run_dem_benchmark, run_tracer_benchmark


@pytest.mark.slow
def test_tracer_benchmark_quick(tmp_path):
    out = tmp_path / "t.json"
    res = run_tracer_benchmark(json_path=out, repeats=1, quick=True, progress=False,
                               stream=open(tmp_path / "t.txt", "w"))
    assert json.loads(out.read_text())["quick"] is True
    methods = {(r["workload"], r["method"]) for r in res["rows"]}
    assert {("W2", "plain scipy"), ("W2", "fine scan"), ("W2", "collocation"), ("W3", "tracer"),
            ("W4", "tracer"), ("W5", "tracer"), ("W6", "tracer")} <= methods
    s = res["summary"]
    assert s["w2_complete"] and s["w3_complete"] and s["fine_scan_complete"]
    assert res["cold"]["import_pochhammer_s"] > 0


@pytest.mark.slow
def test_dem_benchmark_quick(tmp_path):
    res = run_dem_benchmark(json_path=tmp_path / "d.json", repeats=1, quick=True,
                            stream=open(tmp_path / "d.txt", "w"))
    assert res["dt_sweep"] and res["study_sweep"] and res["particle_steps_per_s"] > 0
