"""The study's tables on a terminal and its files: study.json, properties.csv, rss.csv and
the plots, written into a new folder that takes the output folder's place by one rename."""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from pathlib import Path

from .plots import write_plots
from .results import StudyResult

__all__ = ["print_tables", "write_outputs", "check_out_dir", "PROPERTY_COLUMNS", "OUTPUT_FILES",
           "MARKER"]

#: The file by which an output folder says it was written by the study, and what else.
MARKER = ".pochhammer-study"

#: Columns of properties.csv (SI units: kg/m^3, N/m, Pa).
PROPERTY_COLUMNS = ("spacing_over_radius", "stiffness_source", "particle_count", "particle_density",
                    "contact_stiffness", "contact_modulus", "youngs_modulus_dem")
#: Every file a study writes (plots only where they apply).
OUTPUT_FILES = ("study.json", "properties.csv", "rss.csv", "velocities.png", "signals.png",
                "pcc.png", "rss_vs_spacing.png")


def print_tables(result: StudyResult, stream) -> None:
    """The properties and velocity tables, the best spacings, the search and sensitivity."""
    print("properties (SI units):", file=stream)
    print(f"{'d/R':>5} {'source':>10} {'N':>4} {'rho_p':>9} {'K_n (N/m)':>11} {'E_c (Pa)':>11} "
          f"{'E_DEM (GPa)':>11} {'RSS (m/s)^2':>12} {'RSS measured':>13}", file=stream)
    for m in result.models:
        v = m.velocities
        print(f"{m.spacing_over_radius:5.3g} {m.stiffness_source:>10} {v.particle_count:4d} "
              f"{v.particle_density:9.1f} {m.contact_stiffness:11.4g} {m.contact_modulus:11.4g} "
              f"{m.youngs_modulus_dem / 1e9:11.2f} {m.rss:12.4g} "
              f"{m.rss_measured:9.4g} ({m.frequencies_measured})", file=stream)
    f = result.config.frequencies
    print("velocities (m/s):  f_kHz  " + " ".join(f"{x / 1e3:7.0f}" for x in f), file=stream)
    print("  theory c_g             " + " ".join(f"{x:7.1f}" for x in result.theory_group_velocity_m_s),
          file=stream)
    print("  theory peak-to-peak    " + " ".join(f"{x:7.1f}" for x in result.theory_peak_to_peak_m_s),
          file=stream)
    for m in result.models:
        lab = f"  {m.spacing_over_radius:.3g}R {m.stiffness_source:<10}"
        print(f"{lab:<24} " + " ".join(f"{x:7.1f}" for x in m.velocities.velocities_m_s), file=stream)
    for src in ("published", "calibrated"):
        if src in result.config.sources:
            print(f"best {src}: d = {result.best(src)}R", file=stream)
    if result.optimum:
        o = result.optimum
        print(f"optimum spacing (continuous search, K_n recalibrated): d = {o.spacing_over_radius:.4f}R, "
              f"RSS = {o.rss:.4g} (m/s)^2", file=stream)
    for dlt, order in (result.sensitivity_ranking.items() if result.config.search else ()):
        print(f"ranking with E_DEM {dlt}: " + " < ".join(f"{x}R" for x in order), file=stream)


def _write_csvs(result: StudyResult, data: dict, folder: Path) -> None:
    with (folder / "properties.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(PROPERTY_COLUMNS)
        for m in data["models"]:
            w.writerow([m[c] for c in PROPERTY_COLUMNS])
    with (folder / "rss.csv").open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["spacing_over_radius", "stiffness_source", "rss_m2_s2", "rss_measured_m2_s2",
                    "frequencies_measured"]
                   + [f"v_{f / 1e3:g}khz_m_s" for f in result.config.frequencies])
        for m in result.models:
            w.writerow([m.spacing_over_radius, m.stiffness_source, m.rss, m.rss_measured,
                        m.frequencies_measured] + list(m.velocities.velocities_m_s))
        w.writerow(["theory", "group_velocity", 0.0, 0.0, len(result.config.frequencies)]
                   + list(result.theory_group_velocity_m_s))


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


def write_outputs(result: StudyResult, out_dir, *, overwrite: bool = False) -> Path:
    """Write study.json, the CSVs and the plots into ``out_dir``; returns the folder.

    Everything is written into a new folder beside ``out_dir`` first; only when all of
    it exists does that folder take ``out_dir``'s place, by one atomic rename (an earlier
    run's folder is moved aside just before, and deleted after). A failure or an
    interrupt leaves ``out_dir`` as it was: no partial output, no mix of two runs, no
    stale files of an earlier run. See :func:`check_out_dir` for what may be replaced.
    """
    out = check_out_dir(out_dir, overwrite=overwrite)
    parent = out.resolve().parent
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.partial-"))
    try:
        data = result.to_dict()
        (tmp / "study.json").write_text(json.dumps(data, indent=1))
        _write_csvs(result, data, tmp)
        write_plots(result, tmp)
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
