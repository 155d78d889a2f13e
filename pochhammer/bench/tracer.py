"""What accuracy costs: the tracer benchmark (``pochhammer bench tracer``).

Workloads
---------
W1  the study's rod, L(0,1) phase and group velocity at 50-150 kHz in 10 kHz steps;
W2  nu = 0.3, every mode, 1000 frequencies with omega a / c_s from 0.01 to 20.

For each tolerance ``rtol`` and for the mpmath path at several ``dps`` the table gives
the largest error against a reference (every root polished by Newton's method in
mpmath at ``REFERENCE_DPS`` digits) and the median warm time of several runs. The plain
SciPy approach (a phase-velocity grid per frequency, then ``brentq`` on every sign
change) runs on W2 in the same process for the speed ratio. Cold times (first call in a
new process, with and without the Numba cache) are measured in subprocesses.
"""

from __future__ import annotations

import math
import os
import platform
import subprocess
import sys
import tempfile

import numpy as np
from scipy.optimize import brentq

from .. import knak2022
from .._determinant import scaled_value
from .._rod import speed_ratio_squared
from .._tracer import _mp_polish, solve_roots
from ..progress import Progress
from ._common import check_output_paths, finish_loglog, loglog_axes, median_warm, write_outputs

__all__ = ["run_tracer_benchmark", "plain_scipy_roots", "REFERENCE_DPS", "TOLERANCES"]

#: Digits of the mpmath reference every error is measured against.
REFERENCE_DPS = 40
#: Tolerances on k swept by the benchmark.
TOLERANCES = (1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14)
#: mpmath polishing precisions swept by the benchmark.
MPMATH_DPS = (20, 30)
#: Phase-velocity grid points per frequency of the plain SciPy approach.
PLAIN_GRID = 400


def _workloads(quick: bool):
    rod = knak2022.ROD
    r1 = rod.speed_ratio_squared
    f1 = np.asarray(knak2022.FREQUENCIES)
    w1 = 2 * math.pi * f1 * rod.radius / rod.c_s
    nu = 0.3
    r2 = speed_ratio_squared(nu)
    w2 = np.linspace(0.01, 20.0, 100 if quick else 1000)
    return {"W1": (r1, w1, True), "W2": (r2, w2, False)}


def plain_scipy_roots(r: float, w: np.ndarray, *, grid: int = PLAIN_GRID):
    """What a Python user writes first: per frequency, scan phase speed c = w/x on a grid
    from 0.5 c_s to 4 c_p, then ``brentq`` on each sign change of the determinant.

    Returns (query index, x) of the roots found. Roots closer than the grid, and roots
    near cutoffs (phase speed beyond the grid), are missed.
    """
    c = np.linspace(0.5, 4.0 / math.sqrt(r), grid)  # in units of c_s
    qs, xs = [], []
    for q, wq in enumerate(w):
        x = wq / c
        d = scaled_value(x, np.full_like(x, wq), r)
        idx = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
        for i in idx:
            root = brentq(lambda xx: float(scaled_value(xx, wq, r)), x[i + 1], x[i],
                          xtol=1e-14, rtol=1e-13)
            qs.append(q)
            xs.append(root)
    return np.asarray(qs, dtype=int), np.asarray(xs)


def _reference(r, w, only_l01, progress):
    roots = solve_roots(r, w)
    x = roots.x.copy()
    s = roots.slope.copy()
    for i in range(x.size):
        if x[i] > 0:
            x[i], s[i], ok, _ = _mp_polish(roots.x[i], roots.w[i], r, REFERENCE_DPS)
            if not ok:
                raise RuntimeError(f"reference polish failed at w={roots.w[i]}")
        progress.advance()
    sel = roots.mode == 1 if only_l01 else np.ones(x.size, bool)
    return roots.query[sel], roots.mode[sel], x[sel], s[sel], roots.w[sel]


def _errors(x, s, w, ref):
    _, _, xr, sr, wr = ref
    pos = xr > 0
    err_k = float(np.max(np.abs(x[pos] - xr[pos]) / xr[pos])) if pos.any() else 0.0
    err_vp = float(np.max(np.abs(w[pos] / x[pos] - wr[pos] / xr[pos]) / (wr[pos] / xr[pos]))) if pos.any() else 0.0
    err_vg = float(np.max(np.abs(s - sr)))  # relative to c_s (c_g -> 0 at cutoffs)
    return err_k, err_vp, err_vg


def _cold_times(quick: bool) -> dict:
    """First W2 call in a new process: compiling (empty Numba cache) and from the cache."""
    code = ("import time,numpy as np;t=time.perf_counter();"
            "from pochhammer._tracer import solve_roots;"
            f"solve_roots({speed_ratio_squared(0.3)!r}, np.linspace(0.01, 20.0, {100 if quick else 1000}));"
            "print(time.perf_counter()-t)")
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for key in ("cold_compile_s", "cold_cached_s"):
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                               env=env, check=True)
            out[key] = float(p.stdout.strip().splitlines()[-1])
    return out


def run_tracer_benchmark(*, json_path=None, plot_path=None, repeats: int = 5,
                         quick: bool = False, stream=None, progress: bool | None = None) -> dict:
    """Run the benchmark, print the table, write JSON and a plot only where a path is given.

    ``progress``: a bar on stderr (True, False, or None for "when it is a terminal")."""
    check_output_paths(json_path=json_path, plot_path=plot_path)
    stream = stream if stream is not None else sys.stdout
    loads = _workloads(quick)
    refs = {}
    total = sum(solve_roots(r, w).x.size for r, w, _ in loads.values())
    with Progress(total, "mpmath reference", enabled=progress) as prog:
        for name, (r, w, l01) in loads.items():
            refs[name] = _reference(r, w, l01, prog)
    rows = []
    dps_list = MPMATH_DPS[:1] if quick else MPMATH_DPS
    n_rows = len(loads) * (len(TOLERANCES) + len(dps_list)) + 1
    with Progress(n_rows, "benchmark", enabled=progress) as prog:
        for name, (r, w, l01) in loads.items():
            ref = refs[name]
            for rtol in TOLERANCES:
                t, roots = median_warm(lambda: solve_roots(r, w, rtol=rtol), repeats)
                sel = roots.mode == 1 if l01 else np.ones(roots.x.size, bool)
                complete = bool(sel.sum() == ref[2].size and np.array_equal(roots.mode[sel], ref[1]))
                rows.append(dict(workload=name, method="tracer", setting=f"rtol={rtol:g}",
                                 roots=int(sel.sum()), complete=complete,
                                 errors=_errors(roots.x[sel], roots.slope[sel], roots.w[sel], ref),
                                 warm_s=t, runs=repeats))
                prog.advance()
            for dps in dps_list:
                reps = 1 if name == "W2" else min(repeats, 3)
                t, roots = median_warm(lambda: solve_roots(r, w, precision="mpmath", dps=dps), reps)
                sel = roots.mode == 1 if l01 else np.ones(roots.x.size, bool)
                rows.append(dict(workload=name, method="tracer+mpmath", setting=f"dps={dps}",
                                 roots=int(sel.sum()), complete=True,
                                 errors=_errors(roots.x[sel], roots.slope[sel], roots.w[sel], ref),
                                 warm_s=t, runs=reps))
                prog.advance()
        r, w, _ = loads["W2"]
        t, (qp, xp) = median_warm(lambda: plain_scipy_roots(r, w), max(1, min(repeats, 3)))
        ref = refs["W2"]
        # match every reference root to the plain root of the same frequency nearest to it
        err = 0.0
        found = 0
        for q in range(w.size):
            xr = np.sort(ref[2][ref[0] == q])
            xq = np.sort(xp[qp == q])
            for xi in xr:
                if xq.size and np.min(np.abs(xq - xi)) <= 1e-6 * max(xi, 1e-3):
                    found += 1
                    err = max(err, float(np.min(np.abs(xq - xi)) / max(xi, 1e-300)))
        rows.append(dict(workload="W2", method="plain scipy", setting=f"grid={PLAIN_GRID}, brentq",
                         roots=int(xp.size), complete=bool(found == ref[2].size),
                         errors=(err, math.nan, math.nan), warm_s=t, runs=max(1, min(repeats, 3)),
                         found_of_reference=f"{found}/{ref[2].size}"))
        prog.advance()
    plain_t = rows[-1]["warm_s"]
    w2_12 = next(rw for rw in rows if rw["workload"] == "W2" and rw["setting"] == "rtol=1e-12")
    summary = dict(w2_rtol1e12_warm_s=w2_12["warm_s"], plain_scipy_warm_s=plain_t,
                   speedup=plain_t / w2_12["warm_s"], w2_complete=w2_12["complete"])
    cold = _cold_times(quick)
    result = dict(rows=rows, summary=summary, cold=cold, reference_dps=REFERENCE_DPS,
                  machine=dict(python=platform.python_version(), cpu_count=os.cpu_count(),
                               platform=platform.platform()), quick=quick)
    _print_table(result, stream)
    write_outputs(result, _plot, json_path=json_path, plot_path=plot_path, stream=stream)
    return result


def _print_table(result, stream):
    print(f"{'workload':8} {'method':14} {'setting':22} {'roots':>6} {'complete':>8} "
          f"{'err_k':>9} {'err_vp':>9} {'err_vg/cs':>9} {'warm_ms':>9}", file=stream)
    for rw in result["rows"]:
        ek, ep, eg = rw["errors"]
        print(f"{rw['workload']:8} {rw['method']:14} {rw['setting']:22} {rw['roots']:6d} "
              f"{str(rw['complete']):>8} {ek:9.1e} {ep:9.1e} {eg:9.1e} {1e3 * rw['warm_s']:9.2f}",
              file=stream)
    s, c = result["summary"], result["cold"]
    print(f"W2 at rtol=1e-12: {1e3 * s['w2_rtol1e12_warm_s']:.2f} ms warm (median), "
          f"plain SciPy {1e3 * s['plain_scipy_warm_s']:.0f} ms: {s['speedup']:.0f}x faster; "
          f"all roots found: {s['w2_complete']}", file=stream)
    print(f"cold (new process, W2): {c['cold_compile_s']:.2f} s compiling, "
          f"{c['cold_cached_s']:.2f} s from the Numba cache", file=stream)


def _plot(result, path):
    fig, ax = loglog_axes()
    marks = {"tracer": "o-", "tracer+mpmath": "s", "plain scipy": "^"}
    for wl in ("W1", "W2"):
        for method, mk in marks.items():
            pts = [(rw["warm_s"], max(rw["errors"][0], 1e-17)) for rw in result["rows"]
                   if rw["workload"] == wl and rw["method"] == method]
            if pts:
                t, e = zip(*pts)
                ax.loglog(t, e, mk, label=f"{wl} {method}")
    finish_loglog(fig, ax, xlabel="warm time per workload (s)", ylabel="max relative error of k",
                  title="What accuracy costs: tracer vs mpmath vs plain SciPy", path=path)
