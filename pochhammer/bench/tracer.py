"""What accuracy costs: the tracer benchmark (``pochhammer bench tracer``).

Workloads
---------
W1  the study's rod, L(0,1) phase and group velocity at 50-150 kHz in 10 kHz steps;
W2  nu = 0.3, every L(0,n), 1000 frequencies with omega a / c_s from 0.01 to 20;
W3  the same for every F(1,n) (the flexural family, F(1,1) from the origin);
W4  nu = 0.3, every L(0,n), 1000 frequencies up to omega a / c_s = 200 (timed only: its
    reference would take minutes);
W5, W6  W2's frequencies (omega b / c_s, b the outer radius) for every L(0,n) and every
    F(1,n) of a pipe of radius ratio PIPE_ETA (timed only; their roots are checked against
    an independent Gazis determinant in the tests).

For each tolerance ``rtol`` and for the mpmath path at several ``dps`` the table gives
the largest error against a reference (every root polished by Newton's method in
mpmath at ``REFERENCE_DPS`` digits) and the median warm time of several runs; the
workloads the targets compare (W2-W6 at rtol 1e-12) are timed interleaved, round by
round (:func:`interleaved_medians`), so that their ratios do not depend on when each
ran on a machine whose speed drifts. Baselines
run on W2 in the same process: the plain SciPy approach (a phase-velocity grid per
frequency, then ``brentq`` on every sign change), the same scan fine enough in k to find
every root, and a Chebyshev-collocation eigen solver (:mod:`pochhammer.bench.collocation`,
GEWtool's method) at the resolution that reaches 1e-8. Each baseline's roots are matched
to the reference, so a method that misses roots says so. Cold times (first call in a new
process, with and without the Numba cache) and the time of ``import pochhammer`` are
measured in subprocesses.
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
from ._common import (check_output_paths, finish_loglog, interleaved_medians, loglog_axes, median_warm,
                      write_outputs)

__all__ = ["run_tracer_benchmark", "plain_scipy_roots", "fine_scan_roots", "collocation_roots",
           "REFERENCE_DPS", "TOLERANCES"]

#: Digits of the mpmath reference every error is measured against.
REFERENCE_DPS = 40
#: Tolerances on k swept by the benchmark.
TOLERANCES = (1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14)
#: mpmath polishing precisions swept by the benchmark.
MPMATH_DPS = (20, 30)
#: Phase-velocity grid points per frequency of the plain SciPy approach.
PLAIN_GRID = 400
#: Grid points in k a per frequency of the complete scan (fine enough for every W2 root).
FINE_GRID = 20_000
#: Chebyshev points (on the folded diameter) tried for the collocation baseline; the
#: smallest that meets COLLOCATION_TARGET on W2 is reported.
COLLOCATION_POINTS = (24, 28, 32, 36, 40, 44, 48, 56)
COLLOCATION_TARGET = 1e-8
#: Radius ratio (inner / outer) of the pipe workloads W5 and W6.
PIPE_ETA = 0.5
#: Rounds of the interleaved timing of the target workloads (W2-W6 at rtol 1e-12): each
#: round times every one once, and each reports its median over the rounds (at least
#: ``repeats``). The machine's speed drifts by up to 2x over minutes; timed one after
#: another, two workloads could fall in different phases and their ratio mislead.
TARGET_ROUNDS = 9


def _workloads(quick: bool):
    """name -> (r, w, only L(0,1), order)."""
    rod = knak2022.ROD
    r1 = rod.speed_ratio_squared
    f1 = np.asarray(knak2022.FREQUENCIES)
    w1 = 2 * math.pi * f1 * rod.radius / rod.c_s
    nu = 0.3
    r2 = speed_ratio_squared(nu)
    w2 = np.linspace(0.01, 20.0, 100 if quick else 1000)
    return {"W1": (r1, w1, True, 0), "W2": (r2, w2, False, 0), "W3": (r2, w2, False, 1)}


def _scan_roots(r: float, w: np.ndarray, grid_of):
    """Per frequency, the determinant's sign changes on the ascending grid ``grid_of(w)``
    in k a, each refined by ``brentq``: (query index, x) of the roots found."""
    qs, xs = [], []
    for q, wq in enumerate(w):
        x = grid_of(wq)
        d = scaled_value(x, np.full_like(x, wq), r)
        for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0):
            qs.append(q)
            xs.append(brentq(lambda xx: float(scaled_value(xx, wq, r)), x[i], x[i + 1],
                             xtol=1e-14, rtol=1e-13))
    return np.asarray(qs, dtype=int), np.asarray(xs)


def fine_scan_roots(r: float, w: np.ndarray, *, grid: int = FINE_GRID):
    """The plain approach made complete: per frequency, a sign-change scan in k a from
    1e-9 to 1.6 w + 1 on ``grid`` points, then ``brentq`` on each sign change."""
    return _scan_roots(r, w, lambda wq: np.linspace(1e-9, 1.6 * wq + 1.0, grid))


def collocation_roots(r: float, w: np.ndarray, n: int):
    """Every real k a > 0 at each w by the Chebyshev-collocation eigen solver (L(0,n))."""
    from .collocation import wavenumbers

    qs, xs = [], []
    for q, wq in enumerate(w):
        x = wavenumbers(0, r, float(wq), n, family="longitudinal", x_max=1.6 * wq + 1.0)
        qs += [q] * x.size
        xs += list(x)
    return np.asarray(qs, dtype=int), np.asarray(xs)


def _match(ref, qp, xp, nq):
    """(roots of the reference found, largest relative error): a reference root is found
    if a root of the same frequency is within 1e-6 of it; the error is the largest
    distance to the nearest root over every reference root that has one within 1e-2 (so
    a root found too inaccurately to count still shows in the error)."""
    err, found = 0.0, 0
    for q in range(nq):
        xr = ref[2][ref[0] == q]
        xq = np.sort(xp[qp == q])
        for xi in xr:
            if not xq.size:
                continue
            d = float(np.min(np.abs(xq - xi))) / max(xi, 1e-3)
            found += d <= 1e-6
            if d <= 1e-2 and xi > 0:
                err = max(err, float(np.min(np.abs(xq - xi)) / xi))
    return found, err


def plain_scipy_roots(r: float, w: np.ndarray, *, grid: int = PLAIN_GRID):
    """What a Python user writes first: per frequency, scan phase speed c = w/x on a grid
    from 0.5 c_s to 4 c_p, then ``brentq`` on each sign change of the determinant.

    Returns (query index, x) of the roots found. Roots closer than the grid, and roots
    near cutoffs (phase speed beyond the grid), are missed.
    """
    c = np.linspace(4.0 / math.sqrt(r), 0.5, grid)  # phase speed, in units of c_s, falling
    return _scan_roots(r, w, lambda wq: wq / c)


def _reference(r, w, only_l01, progress, order=0):
    roots = solve_roots(r, w, order=order)
    x = roots.x.copy()
    s = roots.slope.copy()
    for i in range(x.size):
        if x[i] > 0:
            # the extra digits pay for F(1,1)'s cancellation near the origin; the step
            # tolerance stays REFERENCE_DPS's (10^(3 - dps) sat at the rounding floor
            # there, 1e-44 at 47 digits, and converged by luck)
            dps = REFERENCE_DPS + (int(8 * math.log10(1.0 / x[i])) if order and x[i] < 1 else 0)
            x[i], s[i], ok, _ = _mp_polish(roots.x[i], roots.w[i], r, dps, order=order,
                                           tol=10.0 ** (3 - REFERENCE_DPS))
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


def _import_time() -> float:
    """Median of 5 fresh-process timings of ``import pochhammer`` (s)."""
    code = "import time;t=time.perf_counter();import pochhammer;print(time.perf_counter()-t)"
    runs = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                 check=True).stdout.strip()) for _ in range(5)]
    return float(np.median(runs))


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
    total = sum(solve_roots(r, w, order=o).x.size for r, w, _, o in loads.values())
    with Progress(total, "mpmath reference", enabled=progress) as prog:
        for name, (r, w, l01, order) in loads.items():
            refs[name] = _reference(r, w, l01, prog, order)
    rows = []
    dps_list = MPMATH_DPS[:1] if quick else MPMATH_DPS
    n_rows = len(loads) * (len(TOLERANCES) + len(dps_list)) + 6
    with Progress(n_rows, "benchmark", enabled=progress) as prog:
        for name, (r, w, l01, order) in loads.items():
            ref = refs[name]
            for rtol in TOLERANCES:
                t, roots = median_warm(lambda: solve_roots(r, w, rtol=rtol, order=order), repeats)
                sel = roots.mode == 1 if l01 else np.ones(roots.x.size, bool)
                complete = bool(sel.sum() == ref[2].size and np.array_equal(roots.mode[sel], ref[1]))
                rows.append(dict(workload=name, method="tracer", setting=f"rtol={rtol:g}",
                                 roots=int(sel.sum()), complete=complete,
                                 errors=_errors(roots.x[sel], roots.slope[sel], roots.w[sel], ref),
                                 warm_s=t, runs=repeats))
                prog.advance()
            for dps in dps_list:
                reps = 1 if name != "W1" else min(repeats, 3)
                t, roots = median_warm(lambda: solve_roots(r, w, precision="mpmath", dps=dps,
                                                           order=order), reps)
                sel = roots.mode == 1 if l01 else np.ones(roots.x.size, bool)
                rows.append(dict(workload=name, method="tracer+mpmath", setting=f"dps={dps}",
                                 roots=int(sel.sum()), complete=True,
                                 errors=_errors(roots.x[sel], roots.slope[sel], roots.w[sel], ref),
                                 warm_s=t, runs=reps))
                prog.advance()
        r, w, _, _ = loads["W2"]
        ref = refs["W2"]
        reps = max(1, min(repeats, 3))
        baselines = [("plain scipy", f"grid={PLAIN_GRID}, brentq", lambda: plain_scipy_roots(r, w)),
                     ("fine scan", f"grid={FINE_GRID} in k, brentq", lambda: fine_scan_roots(r, w))]
        # the resolution is chosen on w >= 0.1: at the lowest frequencies the quadratic
        # eigenproblem's small k a is ill-conditioned (~1e-6 at w = 0.01 for any n)
        hi = ref[4] >= 0.1
        ref_hi = tuple(a[hi] for a in ref)
        for n in COLLOCATION_POINTS:
            qp, xp = collocation_roots(r, w, n)
            if _match(ref_hi, qp, xp, w.size)[1] <= COLLOCATION_TARGET:
                break
        baselines.append(("collocation", f"{n} Chebyshev points", lambda: collocation_roots(r, w, n)))
        for method, setting, fn in baselines:
            t, (qp, xp) = median_warm(fn, reps)
            found, err = _match(ref, qp, xp, w.size)
            rows.append(dict(workload="W2", method=method, setting=setting, roots=int(xp.size),
                             complete=bool(found == ref[2].size), errors=(err, math.nan, math.nan),
                             warm_s=t, runs=reps, found_of_reference=f"{found}/{ref[2].size}"))
            prog.advance()
        w4 = np.linspace(0.01, 20.0 if quick else 200.0, 1000)
        targets = {"W2": lambda: solve_roots(r, w), "W3": lambda: solve_roots(r, w, order=1),
                   "W4": lambda: solve_roots(r, w4),
                   "W5": lambda: solve_roots(r, w, order=0, eta=PIPE_ETA),
                   "W6": lambda: solve_roots(r, w, order=1, eta=PIPE_ETA)}
        for name in ("W4", "W5", "W6"):
            roots = targets[name]()
            setting = "rtol=1e-12" if name == "W4" else f"rtol=1e-12, eta={PIPE_ETA:g}"
            rows.append(dict(workload=name, method="tracer", setting=setting, roots=int(roots.x.size),
                             complete=None, errors=(math.nan, math.nan, math.nan)))
            prog.advance()
        rounds = max(TARGET_ROUNDS, repeats)
        timed = interleaved_medians(targets, rounds)

    def pick(wl, method, setting=None):
        return next(rw for rw in rows if rw["workload"] == wl and rw["method"] == method
                    and (setting is None or rw["setting"].startswith(setting)))

    # the targets' rows carry the interleaved medians (the ratios between them are what
    # the targets are about; a slow phase of the machine now falls on all of them alike)
    for name, t in timed.items():
        rw = pick(name, "tracer", "rtol=1e-12")
        rw.update(warm_s=t, runs=rounds, timing="interleaved")

    w2_12 = pick("W2", "tracer", "rtol=1e-12")
    w3_12 = pick("W3", "tracer", "rtol=1e-12")
    summary = dict(w2_rtol1e12_warm_s=w2_12["warm_s"], w2_complete=w2_12["complete"],
                   w3_rtol1e12_warm_s=w3_12["warm_s"], w3_complete=w3_12["complete"],
                   w3_over_w2=w3_12["warm_s"] / w2_12["warm_s"],
                   w4_warm_s=pick("W4", "tracer")["warm_s"],
                   w5_pipe_l_warm_s=pick("W5", "tracer")["warm_s"],
                   w6_pipe_f_warm_s=pick("W6", "tracer")["warm_s"])
    summary["w5_over_w2"] = summary["w5_pipe_l_warm_s"] / w2_12["warm_s"]
    summary["w6_over_w2"] = summary["w6_pipe_f_warm_s"] / w2_12["warm_s"]
    for key, method in (("plain_scipy", "plain scipy"), ("fine_scan", "fine scan"),
                        ("collocation", "collocation")):
        rw = pick("W2", method)
        summary[f"{key}_warm_s"] = rw["warm_s"]
        summary[f"{key}_complete"] = rw["complete"]
        summary[f"speedup_vs_{key}"] = rw["warm_s"] / w2_12["warm_s"]
    cold = _cold_times(quick)
    cold["import_pochhammer_s"] = _import_time()
    result = dict(rows=rows, summary=summary, cold=cold, reference_dps=REFERENCE_DPS,
                  machine=dict(python=platform.python_version(), cpu_count=os.cpu_count(),
                               platform=platform.platform()), quick=quick)
    _print_table(result, stream)
    write_outputs(result, _plot, json_path=json_path, plot_path=plot_path, stream=stream)
    return result


def _print_table(result, stream):
    print(f"{'workload':8} {'method':14} {'setting':26} {'roots':>6} {'complete':>8} "
          f"{'err_k':>9} {'err_vp':>9} {'err_vg/cs':>9} {'warm_ms':>9}", file=stream)
    for rw in result["rows"]:
        ek, ep, eg = rw["errors"]
        comp = "n/a" if rw["complete"] is None else str(rw["complete"])
        if "found_of_reference" in rw and not rw["complete"]:
            comp = rw["found_of_reference"]
        print(f"{rw['workload']:8} {rw['method']:14} {rw['setting']:26} {rw['roots']:6d} "
              f"{comp:>8} {ek:9.1e} {ep:9.1e} {eg:9.1e} {1e3 * rw['warm_s']:9.2f}",
              file=stream)
    s, c = result["summary"], result["cold"]
    rounds = next(rw["runs"] for rw in result["rows"] if rw.get("timing") == "interleaved")
    print(f"W2-W6 at rtol=1e-12 timed interleaved: medians of {rounds} rounds, each timing every "
          "one once (after an untimed call)", file=stream)
    print(f"W2 (L(0,n)) at rtol=1e-12: {1e3 * s['w2_rtol1e12_warm_s']:.2f} ms warm (median), all roots "
          f"found: {s['w2_complete']}; {s['speedup_vs_plain_scipy']:.0f}x the plain SciPy scan "
          f"(complete: {s['plain_scipy_complete']}), {s['speedup_vs_fine_scan']:.0f}x the complete "
          f"scan, {s['speedup_vs_collocation']:.0f}x collocation at 1e-8", file=stream)
    print(f"W3 (F(1,n)): {1e3 * s['w3_rtol1e12_warm_s']:.2f} ms, {s['w3_over_w2']:.1f}x W2, all roots "
          f"found: {s['w3_complete']}; W4 (L(0,n) to omega a/c_s = 200): "
          f"{1e3 * s['w4_warm_s']:.1f} ms", file=stream)
    print(f"pipe (eta = {PIPE_ETA:g}): W5 L(0,n) {1e3 * s['w5_pipe_l_warm_s']:.2f} ms "
          f"({s['w5_over_w2']:.1f}x W2), "
          f"W6 F(1,n) {1e3 * s['w6_pipe_f_warm_s']:.2f} ms ({s['w6_over_w2']:.1f}x W2)", file=stream)
    print(f"cold (new process, W2): {c['cold_compile_s']:.2f} s compiling, "
          f"{c['cold_cached_s']:.2f} s from the Numba cache; import pochhammer "
          f"{c['import_pochhammer_s']:.3f} s", file=stream)


def _plot(result, path):
    fig, ax = loglog_axes()
    marks = {"tracer": "o-", "tracer+mpmath": "s", "plain scipy": "^", "fine scan": "v",
             "collocation": "D"}
    for wl in ("W1", "W2", "W3"):
        for method, mk in marks.items():
            pts = [(rw["warm_s"], max(rw["errors"][0], 1e-17), rw["complete"]) for rw in result["rows"]
                   if rw["workload"] == wl and rw["method"] == method]
            if not pts:
                continue
            t, e, comp = zip(*pts)
            missed = not all(comp)
            ax.loglog(t, e, mk, label=f"{wl} {method}" + (" (MISSED ROOTS)" if missed else ""),
                      mfc="none" if missed else None)
    finish_loglog(fig, ax, xlabel="warm time per workload (s)", ylabel="max relative error of k",
                  title="What accuracy costs (open markers: roots missed)", path=path)
