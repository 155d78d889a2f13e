"""The study's figures, drawn on matplotlib ``Figure`` objects (no pyplot, no backend
chosen): velocities, far-end signals, PCC and RSS against spacing."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .results import StudyResult

__all__ = ["write_plots", "render_plots", "design_landscape", "MODEL_PLOTS", "SEARCH_PLOTS",
           "DESIGN_PLOTS"]


def _figure(size):
    from matplotlib.figure import Figure

    return Figure(figsize=size)


def _margins(fig, *, left=0.9, right=0.2, bottom=0.55, top=0.3, **space):
    """Fixed margins in inches (tight_layout would draw every figure once more to measure
    it: half the plots' time)."""
    w, h = fig.get_size_inches()
    fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                        **space)


def _finish(fig, ax, ylabel, path, dpi=120):
    """Label a per-frequency plot and save it."""
    ax.set_xlabel("frequency (kHz)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    _margins(fig)
    fig.savefig(path, dpi=dpi, format="png")


#: velocities.png shows velocities within this fraction of the theory's range; a model
#: whose velocities lie beyond it (the 0.95R published row, about 2.5 km/s) is named in the
#: legend as off scale rather than squashing every other curve.
VELOCITY_VIEW = 0.12


def _velocities(result, f, path):
    fig = _figure((7.5, 4.4))
    ax = fig.subplots()
    cg = np.asarray(result.theory_group_velocity_m_s)
    lo, hi = (1 - VELOCITY_VIEW) * np.nanmin(cg), (1 + VELOCITY_VIEW) * np.nanmax(cg)
    ax.plot(f, cg, "k-", lw=2, label="Pochhammer-Chree L(0,1) $c_g$")
    ax.plot(f, result.theory_peak_to_peak_m_s, "k--", lw=1, label="extractor on theoretical signals")
    for m in result.models:
        v = np.asarray(m.velocities.velocities_m_s, dtype=float)
        off = np.isfinite(v) & ((v < lo) | (v > hi))
        label = f"DEM {m.label}"
        if off[np.isfinite(v)].all():
            label += f" (off scale: {np.nanmedian(v[off]) / 1e3:.2g} km/s)"
        elif off.any():
            label += " (partly off scale)"
        ax.plot(f, v, "o-" if m.stiffness_source == "calibrated" else "s:", ms=4, label=label)
    ax.set_ylim(lo, hi)
    _finish(fig, ax, "velocity (m/s)", path)


def _signals(result, path):
    """Far-end velocity of each model at three frequencies, the theoretical signal of the
    same travel length overlaid; each curve scaled to its own peak (the theoretical
    signal's amplitude factor is left out, see signals.theoretical_signal). The DEM
    signal is drawn on the theory's time grid (every ``decimation``-th sample; its
    Nyquist frequency is 4 times the highest burst's or more)."""
    from matplotlib.ticker import MaxNLocator

    cfg = result.config
    show = [fq for fq in (50e3, 100e3, 150e3) if fq in cfg.frequencies] or list(cfg.frequencies[:3])
    models = [m for m in result.models
              if m.stiffness_source == cfg.sources[-1] and m.interaction == "nearest"]
    fig = _figure((3.4 * len(show), 2.0 * len(models)))
    axes = fig.subplots(len(models), len(show), squeeze=False, sharex=True)
    step = cfg.decimation
    for i, m in enumerate(models):
        v = m.velocities
        for j, fq in enumerate(show):
            a = axes[i, j]
            k = list(cfg.frequencies).index(fq)
            x = v.signals[k][::step]
            a.plot(v.times[::step] * 1e3, x / np.max(np.abs(x)), lw=0.6, label="DEM")
            if m.reference_signals is not None:
                ref = m.reference_signals[k]
                a.plot(cfg.theory_times * 1e3, ref / np.max(np.abs(ref)), lw=0.6, alpha=0.7,
                       label="theory L(0,1)")
            # y given: matplotlib then skips placing the title above every tick label
            # of the axes (0.06 of the figure's 0.44 s)
            a.set_title(f"{m.label}, {fq / 1e3:g} kHz", fontsize=8, y=1.0)
            a.set_ylabel("velocity / peak", fontsize=7)
            a.set_xlabel("time (ms)", fontsize=7)
            a.tick_params(labelsize=7)
            # a small panel needs few ticks, and each is a set of artists to draw (the
            # ticks were most of the figure's time)
            a.set_yticks((-1.0, 0.0, 1.0))
            a.xaxis.set_major_locator(MaxNLocator(4))
    axes[0, 0].legend(fontsize=6, loc="upper left")
    _margins(fig, left=0.6, bottom=0.45, top=0.3, hspace=0.75, wspace=0.3)
    fig.savefig(path, dpi=110, format="png")


def _pcc(result, f, path):
    fig = _figure((7, 3.6))
    ax = fig.subplots()
    for m in result.models:
        ax.plot(f, m.pcc, "o-", ms=3, label=m.label)
    _finish(fig, ax, "PCC of envelopes, DEM vs theory", path)


def _rss_vs_spacing(result, path):
    from .. import knak2022

    fig = _figure((7.5, 4.4))
    ax = fig.subplots()
    pts = sorted(result.spacing_search + result.search_refinement, key=lambda p: p.spacing_over_radius)
    s = [p.spacing_over_radius for p in pts]
    ax.semilogy(s, [p.rss for p in pts], "-", color="C0", lw=0.8, marker=".", ms=3,
                label="RSS vs $c_g$ (K_n calibrated at each d)")
    ax.semilogy(s, [p.rss_signal for p in pts], "-", color="C1", lw=0.8, marker=".", ms=3,
                label="RSS_signal vs extractor on theory")
    for o, metric, c in ((result.optimum, "rss_signal", "C1"), (result.optimum_rss, "rss", "C0")):
        if o is not None:
            ax.semilogy([o.spacing_over_radius], [getattr(o, metric)], "*", color=c, ms=13, mec="k",
                        label=f"optimum by {metric}: N = {o.particle_count}, {o.spacing_over_radius:.4f}R")
    cfg = result.config
    if cfg.rod == knak2022.ROD and abs(cfg.length - knak2022.LENGTH) < 1e-12:
        table = [(k, v) for k, v in knak2022.TABLE2_RSS.items() if k != "FEM"]
        ax.semilogy([k for k, _ in table], [v for _, v in table], "kD", ms=6, mfc="none",
                    label="paper's Table 2 (published E_c)")
        ax.axhline(knak2022.TABLE2_RSS["FEM"], color="k", ls=":", lw=0.8, label="paper's FEM RSS")
    for rule, marker in (("nearest", "ks"), ("geometric", "k^")):
        pub = [m for m in result.models if m.stiffness_source == "published" and m.interaction == rule]
        if pub:
            ax.semilogy([m.spacing_over_radius for m in pub], [m.rss for m in pub], marker, ms=5,
                        label=f"this study, published E_c, {rule} contacts")
    for sp in cfg.spacings:
        ax.axvline(sp, color="0.6", lw=0.6, ls="--")
    ax.set_xlabel("spacing d / R (dashed: the study's spacings)")
    ax.set_ylabel("RSS ((m/s)$^2$)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    _margins(fig)
    fig.savefig(path, dpi=120, format="png")


def design_landscape(points, design, path, *, title: str = "") -> None:
    """RSS_signal over (d, K_n) from every point the design evaluated (log colour scale),
    the design marked: ``points`` and ``design`` are :class:`DesignPoint` values."""
    from matplotlib.colors import LogNorm

    fig = _figure((7.5, 4.6))
    ax = fig.subplots()
    ok = [p for p in points if np.isfinite(p.rss_signal) and p.rss_signal > 0]
    if not ok:  # say so on the figure rather than draw an empty colour scale
        ax.text(0.5, 0.5, "no chain of the design could be measured at every frequency\n"
                "(see the flags in study.json)", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        fig.savefig(path, dpi=120, format="png")
        return
    d = np.array([p.spacing_over_radius for p in ok])
    a = np.array([p.stiffness_factor for p in ok])
    r = np.array([p.rss_signal for p in ok])
    sc = ax.scatter(d, a, c=r, norm=LogNorm(vmin=max(r.min(), 1.0), vmax=r.max()), cmap="viridis_r",
                    s=26, edgecolors="k", linewidths=0.3)
    if len(ok) >= 6:
        ax.tricontour(d, a, np.log10(r), levels=12, colors="0.5", linewidths=0.4)
    cb = fig.colorbar(sc, ax=ax)
    cb.set_label("RSS_signal ((m/s)$^2$)")
    if design is not None:
        ax.plot([design.spacing_over_radius], [design.stiffness_factor], "r*", ms=15, mec="k",
                label=(f"design: N = {design.particle_count}, d = {design.spacing_over_radius:.4f}R, "
                       f"K_n = {design.stiffness_factor:.4f} x calibrated, "
                       f"RSS_signal = {design.rss_signal:.3g}"))
        ax.legend(fontsize=7, loc="upper right")
    ax.axhline(1.0, color="0.6", lw=0.6, ls="--")
    ax.set_xlabel("spacing d / R (each point at the top of its particle count's interval)")
    ax.set_ylabel("K_n / K_n(calibrated: static E_DEM = E)")
    if title:
        ax.set_title(title, fontsize=9)
    _margins(fig, right=0.3)
    fig.savefig(path, dpi=120, format="png")


#: The plots that need only the models (drawn while the search runs), and the one that
#: needs the search.
MODEL_PLOTS = ("velocities.png", "signals.png", "pcc.png")
SEARCH_PLOTS = ("rss_vs_spacing.png",)
DESIGN_PLOTS = ("design_landscape.png",)


def render_plots(result: StudyResult, names) -> dict:
    """The named plots as PNG bytes: {name: bytes}."""
    import io

    f = np.asarray(result.config.frequencies) / 1e3
    draw = {"velocities.png": lambda out: _velocities(result, f, out),
            "signals.png": lambda out: _signals(result, out),
            "pcc.png": lambda out: _pcc(result, f, out),
            "rss_vs_spacing.png": lambda out: _rss_vs_spacing(result, out),
            "design_landscape.png": lambda out: design_landscape(result.design_points, result.design, out)}
    out = {}
    for name in names:
        buf = io.BytesIO()
        draw[name](buf)
        out[name] = buf.getvalue()
    return out


def write_plots(result: StudyResult, folder, rendered: dict | None = None) -> None:
    """velocities.png, signals.png, pcc.png, (after a search) rss_vs_spacing.png and (after
    a design) design_landscape.png;
    ``rendered``: plots already drawn (:func:`render_plots`), written as they are."""
    folder = Path(folder)
    names = (MODEL_PLOTS + (SEARCH_PLOTS if result.spacing_search else ())
             + (DESIGN_PLOTS if result.design_points else ()))
    rendered = dict(rendered or {})
    rendered.update(render_plots(result, [n for n in names if n not in rendered]))
    for name in names:
        (folder / name).write_bytes(rendered[name])
