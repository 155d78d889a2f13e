"""The benchmarks run end to end (their quick mode) and say what they measured: a smoke
test, so that a benchmark the docs quote cannot silently break. Timings are never
asserted (speed is measured by the benchmarks themselves)."""

import json

import pytest

from pochhammer.bench import run_dem_benchmark, run_tracer_benchmark
from pochhammer.bench._common import interleaved_medians
from pochhammer.bench.tracer import TARGET_ROUNDS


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
    targets = [r for r in res["rows"] if r.get("timing") == "interleaved"]
    assert sorted(r["workload"] for r in targets) == ["W2", "W3", "W4", "W5", "W6"]
    assert all(r["runs"] == TARGET_ROUNDS and r["setting"].startswith("rtol=1e-12") for r in targets)
    assert s["w6_pipe_f_warm_s"] == next(r["warm_s"] for r in targets if r["workload"] == "W6")
    assert res["cold"]["import_pochhammer_s"] > 0


@pytest.mark.slow
def test_dem_benchmark_quick(tmp_path):
    res = run_dem_benchmark(json_path=tmp_path / "d.json", repeats=1, quick=True,
                            stream=open(tmp_path / "d.txt", "w"))
    assert res["dt_sweep"] and res["study_sweep"] and res["particle_steps_per_s"] > 0


def test_interleaved_medians_time_every_workload_once_per_round():
    calls = []
    got = interleaved_medians({"a": lambda: calls.append("a"), "b": lambda: calls.append("b")}, 3)
    assert calls == ["a", "a", "b", "b"] * 3  # each round: an untimed call, then the timed one
    assert set(got) == {"a", "b"} and all(t >= 0.0 for t in got.values())
