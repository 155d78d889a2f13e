"""The study (Knak et al. 2022) reproduced, and taken further: ``pochhammer reproduce``.

For each particle spacing and stiffness source (published E_c, or K_n calibrated by a
simulated tensile test): the far-end velocity of the DEM row for 5-cycle bursts at each
frequency (one impulse response per model, convolved with every burst: exact for the
integrator), peak-to-peak velocities, and their RSS against the Pochhammer-Chree L(0,1)
group velocity. Beyond the study: a continuous search over the spacing, the sensitivity
of the ranking to the stiffness calibration, and PCC against theoretical signals.
"""

from __future__ import annotations

import csv
import json
import warnings
import math
import os
import shutil
import tempfile
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import dem
import signals as sg

from ._api import group_velocity
from ._progress import Progress
from ._rod import PAPER_ROD, Rod

__all__ = ["StudyConfig", "run_study", "model_velocities", "make_executor", "SerialExecutor", "DT", "DURATION",
           "THEORY_DT", "SPEED_RANGE_FRACTION"]

#: The study's time step and simulated time, s.
DT = 5e-8
DURATION = 1.5e-3
#: Time step of the theoretical signals, s: every 4th DEM sample (Nyquist 2.5 MHz, far
#: above the bursts' band), so the tracer needs only omega a/c_s < 25.
THEORY_DT = 2e-7
#: Peak search windows: group velocities between these fractions of the long-wave speed
#: (c_0 for the rod; d sqrt(K_n/m) for a DEM row, which a miscalibrated row can be far from).
SPEED_RANGE_FRACTION = (0.6, 1.3)
#: Spacing search: the bracket (in R), the grid, and the stiffness perturbations of the
#: sensitivity analysis (relative change of E_DEM).
SEARCH_BRACKET = (0.5, 1.5)
SEARCH_POINTS = 21
SENSITIVITY = (-0.05, -0.03, -0.01, 0.01, 0.03, 0.05)
#: Golden-section steps after the grid: the bracket (two grid steps) shrinks by 0.618 each.
GOLDEN_STEPS = 10


@dataclass(frozen=True)
class StudyConfig:
    """What the study runs (defaults: the published study)."""

    rod: Rod = PAPER_ROD
    length: float = dem.STUDY_LENGTH
    spacings: tuple = dem.STUDY_SPACINGS
    frequencies: tuple = tuple(float(f) for f in np.arange(50e3, 150e3 + 1, 10e3))
    stiffness: str = "both"
    dt: float = DT
    duration: float = DURATION
    search: bool = True
    cycles: int = sg.DEFAULT_CYCLES

    def __post_init__(self):
        if self.stiffness not in ("published", "calibrated", "both"):
            raise ValueError(f"stiffness={self.stiffness!r} must be 'published', 'calibrated' or 'both'")
        if not self.spacings:
            raise ValueError("spacings must not be empty")
        for s in self.spacings:
            if not 0 < s < 2:
                raise ValueError(f"spacings contains {s!r}; each must satisfy 0 < d/R < 2")
        if self.stiffness in ("published", "both"):
            missing = [s for s in self.spacings if s not in dem.PUBLISHED_CONTACT_MODULUS]
            if missing:
                raise ValueError(f"spacings {missing} have no published contact parameter (the study "
                                 f"gives {sorted(dem.PUBLISHED_CONTACT_MODULUS)}); use --stiffness calibrated")
        if not self.frequencies:
            raise ValueError("frequencies must not be empty")
        for f in self.frequencies:
            if not (math.isfinite(f) and f > 0):
                raise ValueError(f"frequencies contains {f!r}; each must be > 0 Hz")

    @property
    def sources(self):
        return ("published", "calibrated") if self.stiffness == "both" else (self.stiffness,)


def _speed_range(c_long):
    return tuple(x * c_long for x in SPEED_RANGE_FRACTION)


def model_velocities(rod: Rod, spacing: float, contact_stiffness: float, frequencies, *,
                     length: float = dem.STUDY_LENGTH, dt: float = DT, duration: float = DURATION,
                     cycles: int = sg.DEFAULT_CYCLES, keep_signals: bool = False):
    """Peak-to-peak velocities (m/s) of one DEM row at each frequency.

    Returns a dict with ``velocities_m_s``, ``flags`` (reasons, "" when measured),
    ``travel_length`` (m) and, with ``keep_signals``, ``signals`` (n_f, steps+1) and ``times``.
    """
    g = dem.row_geometry(rod, spacing, length=length)
    n = g.particle_count
    scene = dem.study_row(rod, spacing, contact_stiffness=contact_stiffness, length=length,
                          sensors=(dem.Sensor(n - 1, "velocity"),))
    sig = dem.burst_response(scene, frequencies, dt=dt, duration=duration, cycles=cycles)[:, :, 0]
    t = np.arange(sig.shape[1]) * dt
    travel = (n - 1) * g.spacing
    c_long = g.spacing * math.sqrt(contact_stiffness / g.particle_mass)
    vel, flags = [], []
    for k, f in enumerate(frequencies):
        r = sg.peak_to_peak_velocity(t, sig[k], travel, speed_range=_speed_range(c_long),
                                     delay=cycles / (2 * f))
        vel.append(r.velocity)
        flags.append(r.reason)
    out = dict(velocities_m_s=vel, flags=flags, travel_length=travel, particle_count=n,
               particle_density=g.particle_density)
    if keep_signals:
        out["signals"], out["times"] = sig, t
    return out


def _model_task(args):
    """One (spacing, source) model: calibrate if asked, simulate, extract (picklable)."""
    rod, s, source, cfg, keep = args
    g = dem.row_geometry(rod, s, length=cfg.length)
    kn, e_dem = dem.model_stiffness(rod, s, source, length=cfg.length)
    res = model_velocities(rod, s, kn, cfg.frequencies, length=cfg.length, dt=cfg.dt,
                           duration=cfg.duration, cycles=cfg.cycles, keep_signals=keep)
    res.update(spacing_over_radius=s, stiffness_source=source, contact_stiffness=kn,
               contact_modulus=kn / g.radius, youngs_modulus_dem=e_dem)
    return res


class SerialExecutor:
    """The executor interface run in this process (for debugging and determinism tests)."""

    def map(self, fn, *iterables):
        return map(fn, *iterables)

    def shutdown(self, wait=True):
        pass


class DaskExecutor:
    """map/shutdown over a Dask cluster; shutdown closes the client it opened."""

    def __init__(self, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise ValueError(f"scheduler={address!r} needs Dask: pip install 'pochhammer[distributed]'") from None
        self.client = Client(address)

    def map(self, fn, *iterables):
        return self.client.gather(self.client.map(fn, *iterables, pure=False))

    def shutdown(self, wait=True):
        self.client.close()


def make_executor(scheduler: str | None = None, *, workers: int | None = None):
    """An executor (``map``, ``shutdown``): a process pool, or a Dask cluster when a
    scheduler address is given (needs the optional extra ``pochhammer[distributed]``).
    The caller shuts it down."""
    if scheduler:
        return DaskExecutor(scheduler)
    return ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1)


def _rss_for(cfg, theory, s, kn):
    v = model_velocities(cfg.rod, s, kn, cfg.frequencies, length=cfg.length, dt=cfg.dt,
                         duration=cfg.duration, cycles=cfg.cycles)["velocities_m_s"]
    return sg.rss(np.asarray(v), theory), v


def _spacing_search(cfg, theory, prog, ex):
    """RSS against spacing with K_n recalibrated at each d: a grid (through the executor),
    then golden-section refinement around the best grid point."""
    grid = np.linspace(*SEARCH_BRACKET, SEARCH_POINTS)
    rows = []
    for row in ex.map(_search_task, [(cfg, theory, float(s)) for s in grid]):
        rows.append(row)
        prog.advance()
    ok = [row for row in rows if math.isfinite(row[1])]
    best = min(ok, key=lambda row: row[1])
    i = [row[0] for row in rows].index(best[0])
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    cache = {}

    def f(s):
        if s not in cache:
            _, r, kn, v = _search_task((cfg, theory, s))
            cache[s] = (s, r if math.isfinite(r) else math.inf, kn, v)
        return cache[s][1]

    gr = (math.sqrt(5) - 1) / 2
    c, d = b - gr * (b - a), a + gr * (b - a)
    for _ in range(GOLDEN_STEPS):
        if f(c) < f(d):
            b, d = d, c
            c = b - gr * (b - a)
        else:
            a, c = c, d
            d = a + gr * (b - a)
        prog.advance()
    cand = min(list(cache.values()) + [best], key=lambda row: row[1])
    return rows, cand


def _search_task(args):
    """RSS of a row at one spacing with K_n calibrated there (picklable)."""
    cfg, theory, s = args
    kn = dem.calibrate(cfg.rod, s, length=cfg.length).contact_stiffness
    r, v = _rss_for(cfg, theory, s, kn)
    return s, r, kn, v


def _study_body(cfg, tasks, ex, prog, theory_cg, freqs):
    """Models, theory, search and sensitivity (run_study's work between setup and output)."""
    rod = cfg.rod
    models = []
    for res in ex.map(_model_task, tasks):
        models.append(res)
        prog.advance()
    # theoretical signals on a coarser grid; the extractor run on them
    t_th = np.arange(int(round(cfg.duration / THEORY_DT)) + 1) * THEORY_DT
    k_of = sg.l01_wavenumber_table(rod, t_th)
    theory_p2p = []
    for f in freqs:
        x = sg.theoretical_signal(rod, t_th, f, cfg.length, cycles=cfg.cycles, wavenumber=k_of)
        r = sg.peak_to_peak_velocity(t_th, x, cfg.length, speed_range=_speed_range(rod.c_bar),
                                     delay=cfg.cycles / (2 * f))
        theory_p2p.append(r.velocity)
        prog.advance()
    for m in models:
        m["frequencies_hz"] = list(map(float, freqs))
        v = np.asarray(m["velocities_m_s"], dtype=float)
        ok = np.isfinite(v)
        # over every frequency (NaN, with a warning, if any velocity could not be
        # measured), and over the measured ones only, with their count
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sg.DegenerateSignalWarning)
            m["rss"] = sg.rss(v, theory_cg)
        m["rss_measured"] = sg.rss(v[ok], theory_cg[ok]) if ok.any() else math.nan
        m["frequencies_measured"] = int(ok.sum())
        step = int(round(THEORY_DT / cfg.dt))
        m["pcc"] = []
        for k, f in enumerate(freqs):
            ref = sg.theoretical_signal(rod, t_th, f, m["travel_length"], cycles=cfg.cycles,
                                        wavenumber=k_of)
            m["pcc"].append(sg.pcc(sg.envelope(m["signals"][k][::step][:t_th.size]), sg.envelope(ref)))
    optimum, search_rows, sensitivity, ranking = None, [], [], {}
    if cfg.search:
        search_rows, best = _spacing_search(cfg, theory_cg, prog, ex)
        optimum = dict(spacing_over_radius=best[0], rss=best[1], contact_stiffness=best[2],
                       velocities_m_s=list(map(float, best[3])))
        calibrated = {m["spacing_over_radius"]: m["contact_stiffness"] for m in models
                      if m["stiffness_source"] == "calibrated"}
        for s in cfg.spacings:
            kn = calibrated.get(s) or dem.model_stiffness(rod, s, "calibrated", length=cfg.length)[0]
            for dlt in SENSITIVITY:
                r, _ = _rss_for(cfg, theory_cg, s, kn * (1 + dlt))
                sensitivity.append(dict(spacing_over_radius=s, youngs_modulus_change=dlt, rss=r))
                prog.advance()
        ranking = {}
        for dlt in SENSITIVITY:
            rows = sorted((x for x in sensitivity if x["youngs_modulus_change"] == dlt),
                          key=lambda x: x["rss"])
            ranking[f"{dlt:+.2f}"] = [x["spacing_over_radius"] for x in rows]
    return models, theory_p2p, optimum, search_rows, sensitivity, ranking


def run_study(cfg: StudyConfig = StudyConfig(), out_dir=None, *, executor=None,
              progress: bool | None = None, stream=None) -> dict:
    """Run the study; write its tables and plots into ``out_dir`` (if given).

    Files are written into a temporary folder first and moved into ``out_dir`` at the
    end, so a failed run leaves nothing partial behind.
    """
    stream = stream if stream is not None else __import__("sys").stdout
    rod = cfg.rod
    freqs = np.asarray(cfg.frequencies)
    theory_cg = group_velocity(rod, freqs)
    tasks = [(rod, s, src, cfg, True) for s in cfg.spacings for src in cfg.sources]
    n_search = (SEARCH_POINTS + GOLDEN_STEPS) if cfg.search else 0
    total = len(tasks) + len(freqs) + n_search + (len(cfg.spacings) * len(SENSITIVITY) if cfg.search else 0)
    with Progress(total, "reproduce", enabled=progress) as prog:
        own = executor is None
        ex = make_executor() if own else executor
        try:
            models = _study_body(cfg, tasks, ex, prog, theory_cg, freqs)
        finally:
            if own:
                ex.shutdown()
        models, theory_p2p, optimum, search_rows, sensitivity, ranking = models
    result = dict(
        rod=dict(radius_m=rod.radius, density_kg_m3=rod.density, youngs_modulus_pa=rod.youngs_modulus,
                 poisson_ratio=rod.poisson_ratio, length_m=cfg.length),
        dt_s=cfg.dt, duration_s=cfg.duration, frequencies_hz=list(map(float, freqs)),
        theory_group_velocity_m_s=list(map(float, theory_cg)),
        theory_peak_to_peak_m_s=list(map(float, theory_p2p)),
        extractor_bias_m_s=[float(a - b) for a, b in zip(theory_p2p, theory_cg)],
        models=[{k: _plain(v) for k, v in m.items() if k not in ("signals", "times")} for m in models],
        optimum=optimum, spacing_search=[dict(spacing_over_radius=r[0], rss=r[1], contact_stiffness=r[2])
                                         for r in search_rows],
        sensitivity=sensitivity, sensitivity_ranking=ranking,
    )
    for src in cfg.sources:
        ranked = sorted((m for m in result["models"] if m["stiffness_source"] == src),
                        key=lambda m: (not math.isfinite(m["rss"]), m["rss"]))
        result[f"best_{src}"] = ranked[0]["spacing_over_radius"] if ranked else None
    _print_tables(result, stream)
    if out_dir is not None:
        _write_outputs(result, models, Path(out_dir), cfg)
    return result


def _plain(v):
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    return v


def _json_safe(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_json_safe(v) for v in obj]
    return obj


PROPERTY_COLUMNS = ("spacing_over_radius", "stiffness_source", "particle_count", "particle_density",
                    "contact_stiffness", "contact_modulus", "youngs_modulus_dem")


def _print_tables(result, stream):
    print("properties (SI units):", file=stream)
    print(f"{'d/R':>5} {'source':>10} {'N':>4} {'rho_p':>9} {'K_n (N/m)':>11} {'E_c (Pa)':>11} "
          f"{'E_DEM (GPa)':>11} {'RSS (m/s)^2':>12} {'RSS measured':>13}", file=stream)
    for m in result["models"]:
        print(f"{m['spacing_over_radius']:5.3g} {m['stiffness_source']:>10} {m['particle_count']:4d} "
              f"{m['particle_density']:9.1f} {m['contact_stiffness']:11.4g} {m['contact_modulus']:11.4g} "
              f"{m['youngs_modulus_dem'] / 1e9:11.2f} {m['rss']:12.4g} "
              f"{m['rss_measured']:9.4g} ({m['frequencies_measured']})", file=stream)
    f = result["frequencies_hz"]
    print("velocities (m/s):  f_kHz  " + " ".join(f"{x / 1e3:7.0f}" for x in f), file=stream)
    print("  theory c_g             " + " ".join(f"{x:7.1f}" for x in result["theory_group_velocity_m_s"]), file=stream)
    print("  theory peak-to-peak    " + " ".join(f"{x:7.1f}" for x in result["theory_peak_to_peak_m_s"]), file=stream)
    for m in result["models"]:
        lab = f"  {m['spacing_over_radius']:.3g}R {m['stiffness_source']:<10}"
        print(f"{lab:<24} " + " ".join(f"{x:7.1f}" for x in m["velocities_m_s"]), file=stream)
    for key in ("best_published", "best_calibrated"):
        if key in result:
            print(f"{key.replace('_', ' ')}: d = {result[key]}R", file=stream)
    if result["optimum"]:
        o = result["optimum"]
        print(f"optimum spacing (continuous search, K_n recalibrated): d = {o['spacing_over_radius']:.4f}R, "
              f"RSS = {o['rss']:.4g} (m/s)^2", file=stream)
    for dlt, order in result.get("sensitivity_ranking", {}).items():
        print(f"ranking with E_DEM {dlt}: " + " < ".join(f"{x}R" for x in order), file=stream)


def _write_outputs(result, models, out: Path, cfg):
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=out, prefix=".partial-"))
    try:
        (tmp / "study.json").write_text(json.dumps(_json_safe(result), indent=1))
        with (tmp / "properties.csv").open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(PROPERTY_COLUMNS)
            for m in result["models"]:
                w.writerow([m[c] for c in PROPERTY_COLUMNS])
        with (tmp / "rss.csv").open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["spacing_over_radius", "stiffness_source", "rss_m2_s2", "rss_measured_m2_s2",
                        "frequencies_measured"]
                       + [f"v_{f / 1e3:g}khz_m_s" for f in result["frequencies_hz"]])
            for m in result["models"]:
                w.writerow([m["spacing_over_radius"], m["stiffness_source"], m["rss"], m["rss_measured"],
                            m["frequencies_measured"]] + m["velocities_m_s"])
            w.writerow(["theory", "group_velocity", 0.0, 0.0, len(result["frequencies_hz"])]
                       + result["theory_group_velocity_m_s"])
        _plots(result, models, tmp, cfg)
        for p in tmp.iterdir():
            shutil.move(str(p), out / p.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _finish(fig, ax, ylabel, path):
    """Label a per-frequency plot, save it and close it."""
    import matplotlib.pyplot as plt

    ax.set_xlabel("frequency (kHz)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _plots(result, models, out: Path, cfg):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f = np.asarray(result["frequencies_hz"]) / 1e3
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(f, result["theory_group_velocity_m_s"], "k-", lw=2, label="Pochhammer-Chree L(0,1) $c_g$")
    ax.plot(f, result["theory_peak_to_peak_m_s"], "k--", lw=1, label="extractor on theoretical signals")
    for m in models:
        ax.plot(f, m["velocities_m_s"], "o-" if m["stiffness_source"] == "calibrated" else "s:",
                ms=4, label=f"DEM {m['spacing_over_radius']:.3g}R ({m['stiffness_source']})")
    _finish(fig, ax, "velocity (m/s)", out / "velocities.png")

    show = [fq for fq in (50e3, 100e3, 150e3) if fq in cfg.frequencies] or list(cfg.frequencies[:3])
    fig, axes = plt.subplots(len(cfg.spacings), len(show), figsize=(3.3 * len(show), 1.9 * len(cfg.spacings)),
                             squeeze=False, sharex=True)
    for i, s in enumerate(cfg.spacings):
        for j, fq in enumerate(show):
            a = axes[i, j]
            k = list(cfg.frequencies).index(fq)
            for m in models:
                if m["spacing_over_radius"] == s:
                    a.plot(m["times"] * 1e3, m["signals"][k], lw=0.6, label=m["stiffness_source"])
            a.set_title(f"{s:.3g}R, {fq / 1e3:g} kHz", fontsize=8)
            a.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("time (ms)")
    axes[0, 0].set_ylabel("far-end velocity (m/s)", fontsize=7)
    axes[0, 0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(out / "signals.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 3.6))
    for m in models:
        ax.plot(f, m["pcc"], "o-", ms=3, label=f"{m['spacing_over_radius']:.3g}R ({m['stiffness_source']})")
    _finish(fig, ax, "PCC of envelopes, DEM vs theory", out / "pcc.png")

    if result["spacing_search"]:
        fig, ax = plt.subplots(figsize=(6, 3.6))
        s = [r["spacing_over_radius"] for r in result["spacing_search"]]
        r = [r["rss"] for r in result["spacing_search"]]
        ax.semilogy(s, r, "o-", ms=3, label="K_n calibrated at each d")
        o = result["optimum"]
        ax.semilogy([o["spacing_over_radius"]], [o["rss"]], "r*", ms=12, label="optimum")
        ax.set_xlabel("spacing d / R")
        ax.set_ylabel("RSS against L(0,1) $c_g$ ((m/s)$^2$)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / "rss_vs_spacing.png", dpi=120)
        plt.close(fig)
