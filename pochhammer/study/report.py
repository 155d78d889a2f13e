"""The study's tables on a terminal and its files: study.json, properties.csv, rss.csv and
the plots, written into a new folder that takes the output folder's place by one rename."""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from pathlib import Path

from .config import count_interval
from .plots import write_plots
from .results import StudyResult

__all__ = ["print_tables", "design_line", "write_outputs", "check_out_dir", "PROPERTY_COLUMNS", "RSS_COLUMNS",
           "OUTPUT_FILES", "MARKER"]

#: The file by which an output folder says it was written by the study, and what else.
MARKER = ".pochhammer-study"

#: Columns of properties.csv (SI units: kg/m^3, N/m, Pa).
PROPERTY_COLUMNS = ("spacing_over_radius", "stiffness_source", "interaction", "particle_count",
                    "particle_density", "contact_stiffness", "contact_modulus", "youngs_modulus_dem",
                    "youngs_modulus_end_force")
#: Columns of rss.csv before the per-frequency velocities: one row per model.
RSS_COLUMNS = ("spacing_over_radius", "stiffness_source", "interaction", "rss_m2_s2",
               "rss_measured_m2_s2", "frequencies_measured", "rss_signal_m2_s2",
               "rss_signal_measured_m2_s2", "frequencies_signal_measured", "rss_group_delay_m2_s2",
               "rss_group_delay_measured_m2_s2", "frequencies_group_delay_measured", "rss_ridge_m2_s2",
               "rss_ridge_measured_m2_s2", "frequencies_ridge_measured")
#: Every file a study writes (plots only where they apply).
OUTPUT_FILES = ("study.json", "properties.csv", "rss.csv", "velocities.png", "signals.png",
                "pcc.png", "rss_vs_spacing.png", "design_landscape.png")


def _optimum_line(name, o, cfg) -> str:
    lo, hi = count_interval(cfg, o.particle_count)
    return (f"{name}: N = {o.particle_count} particles (d/R in ({lo:.4f}, {hi:.4f}]), best at "
            f"d = {o.spacing_over_radius:.4f}R: RSS = {o.rss:.4g}, RSS_signal = {o.rss_signal:.4g} (m/s)^2")


def design_line(p, cfg) -> str:
    """The designed chain in one line: what a DEM user builds."""
    import dem

    R = cfg.rod.radius
    g = dem.row_geometry(cfg.rod, p.spacing_over_radius, length=cfg.length)
    return (f"design (K_n free): N = {p.particle_count} particles at d = {p.spacing_over_radius:.4f}R "
            f"= {p.spacing_over_radius * R * 1e3:.4g} mm, rho_p = {g.particle_density:.6g} kg/m^3, "
            f"K_n = {p.contact_stiffness:.6g} N/m "
            f"(E_c = {p.contact_stiffness / R:.6g} Pa, {p.stiffness_factor:.4f} x the calibrated, "
            f"static E_DEM = {p.youngs_modulus_dem / 1e9:.2f} GPa): RSS_signal = {p.rss_signal:.4g}, "
            f"RSS = {p.rss:.4g} (m/s)^2")


def print_tables(result: StudyResult, stream) -> None:
    """The properties and velocity tables, the best spacings, the search and sensitivity."""
    cfg = result.config
    print("properties (SI units; E_DEM by the tensile test and by the end force under a "
          "homogeneous strain; RSS in (m/s)^2, over every frequency, and in brackets over "
          "the measured ones and their count):", file=stream)
    print(f"{'model':>26} {'N':>4} {'rho_p':>7} {'K_n (N/m)':>10} {'E_c (Pa)':>10} "
          f"{'E_DEM':>7} {'E_end':>7} {'RSS':>9} {'(measured)':>15} {'RSS_signal':>10} "
          f"{'(measured)':>15}", file=stream)
    for m in result.models:
        v = m.velocities
        print(f"{m.label:>26} {v.particle_count:4d} {v.particle_density:7.1f} "
              f"{m.contact_stiffness:10.4g} {m.contact_modulus:10.4g} "
              f"{m.youngs_modulus_dem / 1e9:7.2f} {m.youngs_modulus_end_force / 1e9:7.2f} "
              f"{m.rss:9.4g} {m.rss_measured:10.4g} ({m.frequencies_measured:2d}) "
              f"{m.rss_signal:10.4g} {m.rss_signal_measured:10.4g} ({m.frequencies_signal_measured:2d})",
              file=stream)
    f = cfg.frequencies
    print("velocities (m/s):  f_kHz      " + " ".join(f"{x / 1e3:7.0f}" for x in f), file=stream)
    print("  theory c_g                 " + " ".join(f"{x:7.1f}" for x in result.theory_group_velocity_m_s),
          file=stream)
    print("  theory peak-to-peak        " + " ".join(f"{x:7.1f}" for x in result.theory_peak_to_peak_m_s),
          file=stream)
    for m in result.models:
        print(f"  {m.label:<26} " + " ".join(f"{x:7.1f}" for x in m.velocities.velocities_m_s),
              file=stream)
    for title, theory, key in (("the cross-spectrum group delay", result.theory_group_delay_m_s,
                                "group_delay"), ("the STFT ridge", result.theory_ridge_m_s, "ridge")):
        print(f"by {title} (m/s; RSS against c_g in (m/s)^2):", file=stream)
        print(f"  theory {key.replace('_', ' '):<19} " + " ".join(f"{x:7.1f}" for x in theory),
              file=stream)
        for m in result.models:
            v = getattr(m, f"velocities_{key}_m_s")
            print(f"  {m.label:<26} " + " ".join(f"{x:7.1f}" for x in v)
                  + f"   RSS {getattr(m, f'rss_{key}'):.4g} ({getattr(m, f'frequencies_{key}_measured')} "
                  f"measured: {getattr(m, f'rss_{key}_measured'):.4g})", file=stream)
    for src in ("published", "calibrated"):
        if src in cfg.sources:
            print(f"best {src}: d = {result.best(src)}R by RSS, {result.best(src, 'rss_signal')}R by "
                  "RSS_signal", file=stream)
    measured = result.signal_frequencies_hz
    if len(measured) < len(cfg.frequencies):
        print(f"RSS_signal is taken over the {len(measured)} of {len(cfg.frequencies)} frequencies at which "
              "the extractor can measure the rod's theoretical signal: "
              + ", ".join(f"{f / 1e3:g}" for f in measured) + " kHz", file=stream)
    if result.optimum:
        print(_optimum_line("optimum by RSS_signal (K_n recalibrated)", result.optimum, cfg), file=stream)
    if result.optimum_rss:
        print(_optimum_line("optimum by RSS", result.optimum_rss, cfg), file=stream)
    if result.design:
        print(design_line(result.design, cfg), file=stream)
    if cfg.search:
        for metric, name in (("rss", "RSS"), ("rss_signal", "RSS_signal")):
            for dlt, order in result.sensitivity_ranking(metric).items():
                print(f"ranking by {name} with E_DEM {dlt}: " + " < ".join(f"{x}R" for x in order),
                      file=stream)
    flagged = sum(1 for m in result.models for r in m.velocities.flags if r) + sum(
        1 for r in result.theory_flags if r)
    if flagged:
        print(f"{flagged} velocities could not be measured: their reasons are in study.json "
              "(flags, theory_flags)", file=stream)


def _write_csvs(result: StudyResult, data: dict, folder: Path) -> None:
    with (folder / "properties.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(PROPERTY_COLUMNS)
        for m in data["models"]:
            w.writerow([m[c] for c in PROPERTY_COLUMNS])
    with (folder / "rss.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(RSS_COLUMNS + tuple(f"v_{f / 1e3:g}khz_m_s" for f in result.config.frequencies))
        for m in data["models"]:
            w.writerow([m["spacing_over_radius"], m["stiffness_source"], m["interaction"], m["rss"],
                        m["rss_measured"], m["frequencies_measured"], m["rss_signal"],
                        m["rss_signal_measured"], m["frequencies_signal_measured"],
                        m["rss_group_delay"], m["rss_group_delay_measured"],
                        m["frequencies_group_delay_measured"], m["rss_ridge"], m["rss_ridge_measured"],
                        m["frequencies_ridge_measured"]] + m["velocities_m_s"])


def _foreign_entries(out: Path) -> list:
    """Entries of an existing output folder that an earlier study run did not write."""
    names = {p.name for p in out.iterdir()}
    marker = out / MARKER
    ours = {MARKER}
    if marker.is_file():
        try:
            ours |= set(json.loads(marker.read_text())["files"])
        except (ValueError, KeyError, TypeError):
            ours = set()
    return sorted(names - ours) if names else []


def check_out_dir(out_dir, *, overwrite: bool = False) -> Path:
    """Refuse, before any work, an output folder the study cannot or may not write.

    The folder may be new, empty, or hold an earlier run's outputs (listed in its
    ``.pochhammer-study`` marker), which the new run replaces as a whole; a folder that
    holds anything else is refused unless ``overwrite``.
    """
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"out_dir={str(out)!r} exists and is not a folder")
    parent = out.resolve().parent
    if not parent.is_dir():
        raise ValueError(f"out_dir={str(out)!r}: its parent folder {str(parent)!r} does not exist")
    try:  # the run writes beside the folder and renames into it: that must be possible here
        Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.probe-")).rmdir()
    except OSError as exc:
        raise ValueError(f"out_dir={str(out)!r}: cannot write in {str(parent)!r} ({exc.strerror})") from None
    if out.is_dir():
        foreign = _foreign_entries(out)
        if foreign and not overwrite:
            raise ValueError(f"out_dir={str(out)!r} holds {foreign[:3]}{' ...' if len(foreign) > 3 else ''}"
                             " that pochhammer did not write; choose another folder, or replace "
                             "the folder as a whole with overwrite=True (--overwrite)")
    return out


def write_outputs(result: StudyResult, out_dir, *, overwrite: bool = False,
                  rendered: dict | None = None) -> Path:
    """Write study.json, the CSVs and the plots into ``out_dir``; returns the folder.

    Everything is written into a new folder beside ``out_dir`` first; only when all of
    it exists does that folder take ``out_dir``'s place, by one atomic rename (an earlier
    run's folder is moved aside just before, and deleted after). A failure or an
    interrupt leaves ``out_dir`` as it was: no partial output, no mix of two runs, no
    stale files of an earlier run. See :func:`check_out_dir` for what may be replaced.
    ``rendered``: plots already drawn ({file name: PNG bytes}), written as they are.
    """
    out = check_out_dir(out_dir, overwrite=overwrite)
    parent = out.resolve().parent
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.partial-"))
    try:
        data = result.to_dict()
        (tmp / "study.json").write_text(json.dumps(data, indent=1))
        _write_csvs(result, data, tmp)
        write_plots(result, tmp, rendered)
        files = sorted(p.name for p in tmp.iterdir())
        (tmp / MARKER).write_text(json.dumps({"written_by": "pochhammer reproduce",
                                              "files": files}, indent=1))
        if out.exists():
            aside = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.old-"))
            aside.rmdir()
            os.rename(out, aside)
            try:
                os.rename(tmp, out)
            except BaseException:
                os.rename(aside, out)
                raise
            shutil.rmtree(aside, ignore_errors=True)
        else:
            os.rename(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out
