"""What accuracy costs in the DEM chain (``pochhammer bench dem``).

- dt sweep: the study's row (d = 1.03R, published stiffness), a 100 kHz burst, the
  far-end velocity over 1.5 ms against the exact modal solution; error and warm time for
  dt from the study's 5e-8 s up to 0.95 of the stability limit, for velocity Verlet, and
  for the exact modal propagator (``modal_signals``), which has no stability limit.
- the study's sweep (4 spacings x 11 frequencies x 1.5 ms at dt = 5e-8 s): direct
  integration of all 44 runs, and the exact LTI path (one impulse response per spacing,
  FFT convolution per frequency); cold (new process, empty Numba cache) and warm (the
  median of 5 x repeats runs, on threads kept between runs).
- particle-steps per second for a chain of 1e5 particles.
"""

from __future__ import annotations

import functools
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

from dem import (NearestNeighbours, NormalSpring, OverlapRemoval, Particles, Scene, Sensor,
                 burst_response, critical_timestep, modal_response, modal_signals, row_geometry,
                 simulate, study_row, tone_burst_force)
from signals import tone_burst

from .. import knak2022
from ..progress import Progress
from ._common import check_output_paths, finish_loglog, loglog_axes, median_warm, write_outputs

__all__ = ["run_dem_benchmark", "study_sweep"]

ROD = knak2022.ROD
STUDY_DT = knak2022.DT
STUDY_DURATION = knak2022.DURATION
STUDY_FREQUENCIES = knak2022.FREQUENCIES
STUDY_LENGTH = knak2022.LENGTH
#: The study sweep is timed this many times ``repeats`` (it takes about 20 ms).
SWEEP_REPEATS_FACTOR = 5


def _row(s, **kw):
    """The paper's row at spacing s with its published contact modulus."""
    return study_row(ROD, s, length=STUDY_LENGTH,
                     contact_modulus=knak2022.published_contact_modulus(s), **kw)


def _median(fn, repeats):
    return median_warm(fn, repeats)[0]


def study_sweep(method: str = "convolution", *, dt: float = STUDY_DT,
                duration: float = STUDY_DURATION, frequencies=STUDY_FREQUENCIES,
                spacings=knak2022.SPACINGS):
    """Far-end velocity of every (spacing, frequency) run: dict spacing -> (n_f, steps+1)."""

    def one(s):
        n = row_geometry(ROD, s, length=STUDY_LENGTH).particle_count
        scene = _row(s, sensors=(Sensor(n - 1, "velocity"),))
        if method == "direct":
            return np.asarray([simulate(scene.with_(excitations=(tone_burst_force(0, f, dt),)),
                                        duration=duration, dt=dt).signal(0) for f in frequencies])
        # the kernels release the GIL, so the spacings run on both cores
        return burst_response(scene, frequencies, dt=dt, duration=duration)[:, :, 0]

    return dict(zip(spacings, _threads().map(one, spacings)))


@functools.cache
def _threads():
    """The sweep's threads, started by its first call and kept, as a program that runs
    sweeps would keep them: a new pool per call cost 2 ms of a 20 ms sweep (its threads
    start, and the per-thread product buffers of the convolution are faulted in again)."""
    from concurrent.futures import ThreadPoolExecutor

    return ThreadPoolExecutor(max_workers=os.cpu_count() or 1)


def _dt_sweep(repeats, quick):
    s = 1.03
    scene = _row(s)
    n = scene.particles.count
    scene = scene.with_(sensors=(Sensor(n - 1, "velocity"),))
    limit = critical_timestep(scene)
    f = 100e3
    T = 5 / f
    rows = []
    fracs = [STUDY_DT / limit, 0.1, 0.3, 0.6, 0.95] if not quick else [0.1, 0.6]
    x, wq = np.polynomial.legendre.leggauss(2000)
    tq = 0.5 * T * (x + 1)
    wgt = 0.5 * T * wq * tone_burst(tq, f)

    def integrals(om):
        om = np.atleast_1d(om)[None, :]
        return ((wgt[:, None] * np.cos(om * tq[:, None])).sum(0), (wgt[:, None] * np.sin(om * tq[:, None])).sum(0),
                wgt.sum(), (wgt * tq).sum())

    for fr in fracs:
        dt = fr * limit
        sc = scene.with_(excitations=(tone_burst_force(0, f, dt),))
        res = simulate(sc, duration=STUDY_DURATION, dt=dt)
        after = res.times > 1.01 * T
        _, v = modal_response(sc, 0, n - 1, res.times[after], integrals)
        err = float(np.max(np.abs(res.signal(0)[after] - v)) / np.max(np.abs(v)))
        t = _median(lambda: simulate(sc, duration=STUDY_DURATION, dt=dt), repeats)
        rows.append(dict(method="verlet", dt_s=dt, dt_over_limit=fr, steps=res.steps, rel_error=err,
                         warm_s=t))
    # the exact modal propagator: no stability limit, no phase error (force interpolation only)
    for fr in ([STUDY_DT / limit, 0.3, 0.95, 2.0] if not quick else [0.3, 2.0]):
        dt = fr * limit
        steps = int(math.ceil(STUDY_DURATION / dt - 1e-9))
        tt = np.arange(steps + 1) * dt
        force = tone_burst(tt, f)
        _, vm = modal_signals(scene, 0, n - 1, force, dt)
        after = tt > 1.01 * T
        _, v = modal_response(scene, 0, n - 1, tt[after], integrals)
        err = float(np.max(np.abs(vm[after] - v)) / np.max(np.abs(v)))
        t = _median(lambda: modal_signals(scene, 0, n - 1, force, dt), repeats)
        rows.append(dict(method="modal", dt_s=dt, dt_over_limit=fr, steps=steps, rel_error=err,
                         warm_s=t))
    return rows, limit


def _cold_sweep_time():
    code = ("import time;t=time.perf_counter();from pochhammer.bench.dem import study_sweep;"
            "study_sweep('convolution');print(time.perf_counter()-t)")
    with tempfile.TemporaryDirectory() as cache:
        p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=dict(os.environ, NUMBA_CACHE_DIR=cache), check=True)
    return float(p.stdout.strip().splitlines()[-1])


_YADE_SCRIPT = """
import time
R = {R!r}; d = {d!r}; N = {N}; rho_p = {rho!r}; Ec = {Ec!r}
O.materials.append(CohFrictMat(young=Ec, poisson=0.3, density=rho_p, frictionAngle=0,
                               normalCohesion=1e20, shearCohesion=1e20, momentRotationLaw=False))
for i in range(N):
    O.bodies.append(sphere((i * d, 0, 0), R))
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D()],
                             [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True)],
                             [Law2_ScGeom6D_CohFrictPhys_CohesionMoment()]),
             NewtonIntegrator(damping=0.0)]
O.dt = {dt!r}
O.run(1, True)
t = time.time()
O.run({steps}, True)
print("YADE_SECONDS", time.time() - t)
"""


def _yade_seconds_per_run():
    """Wall time of one study run (d = 1.03R, 1.5 ms at dt = 5e-8 s) in Yade, the code the
    study used, if ``yade`` is on the PATH (Debian package); None otherwise. A timing peer
    only: its contact set and law are Yade's cohesive-frictional ones, not checked here."""
    exe = shutil.which("yade")
    if exe is None:
        return None
    g = row_geometry(ROD, 1.03, length=STUDY_LENGTH)
    script = _YADE_SCRIPT.format(R=g.radius, d=g.spacing, N=g.particle_count, rho=g.particle_density,
                                 Ec=knak2022.published_contact_modulus(1.03), dt=STUDY_DT,
                                 steps=int(round(STUDY_DURATION / STUDY_DT)))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "chain.py")
        with open(path, "w") as fh:
            fh.write(script)
        p = subprocess.run([exe, "-n", "-x", path], capture_output=True, text=True, cwd=tmp,
                           timeout=600)
    for line in p.stdout.splitlines():
        if line.startswith("YADE_SECONDS"):
            return float(line.split()[1])
    return None


def _particle_steps(n=100_000, steps=2000):
    p = Particles(np.arange(n) * 1.0, np.full(n, 0.52), np.ones(n))
    scene = Scene(p, NearestNeighbours(1.5), NormalSpring(stiffness=1.0), effects=(OverlapRemoval(),),
                  sensors=(Sensor(n - 1),))
    dt = 0.5 * critical_timestep(scene)
    scene = scene.with_(excitations=(tone_burst_force(0, 0.05, dt),))
    simulate(scene, duration=10 * dt, dt=dt)
    t = time.perf_counter()
    simulate(scene, duration=steps * dt, dt=dt)
    return n * steps / (time.perf_counter() - t)


def _plot(result, path):
    fig, ax = loglog_axes()
    for method, label in (("verlet", "velocity Verlet, dt from 5e-8 s to 0.95 of the limit"),
                          ("modal", "exact modal propagator (no stability limit)")):
        rows = [r for r in result["dt_sweep"] if r.get("method", "verlet") == method]
        ax.loglog([r["warm_s"] for r in rows], [r["rel_error"] for r in rows], "o-", label=label)
    for r in result["dt_sweep"]:
        ax.annotate(f"dt/limit = {r['dt_over_limit']:.2f}", (r["warm_s"], r["rel_error"]),
                    fontsize=7, xytext=(4, 4), textcoords="offset points")
    finish_loglog(fig, ax, xlabel="warm time of one 1.5 ms run (s)",
                  ylabel="far-end velocity error vs exact modal solution",
                  title="DEM: what accuracy costs (d = 1.03R, 100 kHz)", path=path)


def run_dem_benchmark(*, json_path=None, plot_path=None, repeats: int = 5, quick: bool = False,
                      stream=None, progress: bool | None = None) -> dict:
    """Run the DEM benchmark, print its table, write JSON and a plot only where a path is
    given. ``progress``: a bar on stderr (True, False, or None for "on a terminal")."""
    check_output_paths(json_path=json_path, plot_path=plot_path)
    stream = stream if stream is not None else sys.stdout
    with Progress(4, "dem benchmark", enabled=progress) as prog:
        rows, limit = _dt_sweep(max(1, min(repeats, 3)), quick)
        prog.advance()
        # a 20 ms sweep: more runs than the rows get, so that the median is not one
        # scheduling hiccup (its runs spread from 14 to 26 ms within a minute)
        conv_warm = _median(lambda: study_sweep("convolution"), SWEEP_REPEATS_FACTOR * repeats)
        prog.advance()
        direct_warm = _median(lambda: study_sweep("direct"), 1) if not quick else math.nan
        a = study_sweep("convolution")
        b = study_sweep("direct", spacings=(1.03,), frequencies=(100e3,))
        agree = float(np.max(np.abs(a[1.03][5] - b[1.03][0])) / np.max(np.abs(b[1.03][0])))
        prog.advance()
        cold = _cold_sweep_time()
        pps = _particle_steps(steps=200 if quick else 2000)
        yade = None if quick else _yade_seconds_per_run()
        prog.advance()
    result = dict(dt_sweep=rows, stability_limit_s=limit,
                  study_sweep={"runs": 4 * len(STUDY_FREQUENCIES), "cold_s": cold, "warm_s": conv_warm,
                               "method": "impulse response + FFT convolution (exact for the integrator)",
                               "direct_warm_s": direct_warm, "convolution_vs_direct_rel_diff": agree},
                  particle_steps_per_s=pps, yade_seconds_per_run=yade, quick=quick)
    print(f"stability limit (d = 1.03R, published E_c): {limit:.4g} s", file=stream)
    print(f"{'method':>7} {'dt_s':>10} {'dt/limit':>9} {'steps':>7} {'rel_err':>9} {'warm_ms':>9}",
          file=stream)
    for r in rows:
        print(f"{r['method']:>7} {r['dt_s']:10.3g} {r['dt_over_limit']:9.3f} {r['steps']:7d} "
              f"{r['rel_error']:9.2e} {1e3 * r['warm_s']:9.2f}", file=stream)
    ss = result["study_sweep"]
    direct = ("skipped (--quick)" if math.isnan(ss["direct_warm_s"])
              else f"{ss['direct_warm_s']:.2f} s warm")
    print(f"study sweep, 44 runs x 1.5 ms at dt = 5e-8 s: {1e3 * ss['warm_s']:.1f} ms warm "
          f"(impulse response + convolution), {ss['cold_s']:.2f} s cold; direct integration "
          f"{direct}; the two agree to {agree:.1e}", file=stream)
    print(f"particle-steps per second (1e5 particles, nearest-neighbour chain kernel): {pps:.3g}", file=stream)
    if yade is not None:
        print(f"Yade (the study's code, same row, one run): {yade:.2f} s, so about "
              f"{44 * yade:.0f} s for the 44-run sweep", file=stream)
    write_outputs(result, _plot, json_path=json_path, plot_path=plot_path, stream=stream)
    return result
