"""The study's figures, drawn on matplotlib ``Figure`` objects (no pyplot, no backend
chosen): velocities, far-end signals, PCC and RSS against spacing."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .results import StudyResult

__all__ = ["write_plots"]


def _figure(size):
    from matplotlib.figure import Figure

    return Figure(figsize=size)


def _finish(fig, ax, ylabel, path, dpi=120):
    """Label a per-frequency plot and save it."""
    ax.set_xlabel("frequency (kHz)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)


def _velocities(result, f, path):
    fig = _figure((7, 4.2))
    ax = fig.subplots()
    ax.plot(f, result.theory_group_velocity_m_s, "k-", lw=2, label="Pochhammer-Chree L(0,1) $c_g$")
    ax.plot(f, result.theory_peak_to_peak_m_s, "k--", lw=1, label="extractor on theoretical signals")
    for m in result.models:
        ax.plot(f, m.velocities.velocities_m_s, "o-" if m.stiffness_source == "calibrated" else "s:",
                ms=4, label=f"DEM {m.spacing_over_radius:.3g}R ({m.stiffness_source})")
    _finish(fig, ax, "velocity (m/s)", path)


def _signals(result, path):
    cfg = result.config
    show = [fq for fq in (50e3, 100e3, 150e3) if fq in cfg.frequencies] or list(cfg.frequencies[:3])
    fig = _figure((3.3 * len(show), 1.9 * len(cfg.spacings)))
    axes = fig.subplots(len(cfg.spacings), len(show), squeeze=False, sharex=True)
    for i, s in enumerate(cfg.spacings):
        for j, fq in enumerate(show):
            a = axes[i, j]
            k = list(cfg.frequencies).index(fq)
            for m in result.models:
                if m.spacing_over_radius == s:
                    v = m.velocities
                    a.plot(v.times * 1e3, v.signals[k], lw=0.6, label=m.stiffness_source)
            a.set_title(f"{s:.3g}R, {fq / 1e3:g} kHz", fontsize=8)
            a.tick_params(labelsize=7)
    axes[-1, 0].set_xlabel("time (ms)")
    axes[0, 0].set_ylabel("far-end velocity (m/s)", fontsize=7)
    axes[0, 0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def _pcc(result, f, path):
    fig = _figure((7, 3.6))
    ax = fig.subplots()
    for m in result.models:
        ax.plot(f, m.pcc, "o-", ms=3, label=f"{m.spacing_over_radius:.3g}R ({m.stiffness_source})")
    _finish(fig, ax, "PCC of envelopes, DEM vs theory", path)


def _rss_vs_spacing(result, path):
    fig = _figure((6, 3.6))
    ax = fig.subplots()
    s = [p.spacing_over_radius for p in result.spacing_search]
    r = [p.rss for p in result.spacing_search]
    ax.semilogy(s, r, "o-", ms=3, label="K_n calibrated at each d")
    o = result.optimum
    ax.semilogy([o.spacing_over_radius], [o.rss], "r*", ms=12, label="optimum")
    ax.set_xlabel("spacing d / R")
    ax.set_ylabel("RSS against L(0,1) $c_g$ ((m/s)$^2$)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def write_plots(result: StudyResult, folder) -> None:
    """velocities.png, signals.png, pcc.png and (after a search) rss_vs_spacing.png."""
    folder = Path(folder)
    f = np.asarray(result.config.frequencies) / 1e3
    _velocities(result, f, folder / "velocities.png")
    _signals(result, folder / "signals.png")
    _pcc(result, f, folder / "pcc.png")
    if result.spacing_search:
        _rss_vs_spacing(result, folder / "rss_vs_spacing.png")
