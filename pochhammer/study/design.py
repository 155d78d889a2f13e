"""Beyond the paper: the chain a DEM user should build for a rod and a band, with K_n free
as well as the spacing (the chain tuned for waves rather than for its static modulus).

For each spacing the calibrated K_n (static E_DEM = E) is only a starting point: RSS_signal
is a smooth function of the stiffness factor alpha = K_n / K_n(calibrated), so three
evaluations around alpha = 1 fix a parabola, whose vertex is evaluated for the
GRID_VERTICES spacings it predicts best. Spacings are
taken at the top of their particle count's interval (the chain spans the rod exactly,
(N-1) d = L; see :mod:`pochhammer.study.search` for why d is a count, not a decimal): a
grid over ``cfg.design_bracket``; then every DESIGN_STRIDE-th count around the best grid
point, at the factor interpolated from the grid's best ones; then two finer parabolas
at the best count. The design is the best of every (d, K_n) evaluated, by ``rss_signal``.
"""

from __future__ import annotations

import math

import numpy as np

import dem

from .config import StudyConfig, count_interval
from .models import _task_wavenumber, _wavenumber_table, _worker_wavenumber
from .results import DesignPoint
from .search import _value, rss_at

__all__ = ["design_search", "design_work", "run_design", "DESIGN_STRIDE"]

#: Counts around the best grid spacing: every DESIGN_STRIDE-th one within a grid step.
DESIGN_STRIDE = 3
#: Grid spacings whose parabola vertex is evaluated (those predicting the lowest RSS).
GRID_VERTICES = 3


def _top(cfg: StudyConfig, s: float) -> float:
    """The top of the interval of the particle count that spacing s (d/R) gives."""
    n = dem.row_geometry(cfg.rod, s, length=cfg.length).particle_count
    return count_interval(cfg, n)[1]


def _design_task(args) -> DesignPoint:
    cfg, theory_cg, wavenumber, s, alpha = args
    wavenumber = _worker_wavenumber(cfg, wavenumber)
    kn_cal = dem.calibrate(cfg.rod, s, length=cfg.length).contact_stiffness
    kn = alpha * kn_cal
    p = rss_at(cfg, theory_cg, wavenumber, s, kn)
    e = dem.tensile_test(dem.study_row(cfg.rod, s, contact_stiffness=kn, length=cfg.length)).youngs_modulus
    return DesignPoint(s, p.particle_count, kn, alpha, e, p.rss, p.rss_signal, p.velocities_m_s)


def _vertex(points) -> tuple | None:
    """(alpha, predicted rss_signal) at the vertex of the parabola through three
    (alpha, rss_signal) points, if it opens upward and all three are finite; else None."""
    a = np.array([p.stiffness_factor for p in points])
    r = np.array([p.rss_signal for p in points])
    if not np.all(np.isfinite(r)):
        return None
    c2, c1, c0 = np.polyfit(a, r, 2)
    if not c2 > 0:
        return None
    v = -c1 / (2 * c2)
    return float(v), float(c0 - c1 * c1 / (4 * c2))


def design_work(cfg: StudyConfig) -> int:
    """About the evaluations :func:`design_search` makes (for a progress bar)."""
    return 3 * cfg.design_points + GRID_VERTICES + 18


def design_search(cfg: StudyConfig, theory_cg, wavenumber, executor, progress):
    """The best chain (d, K_n) for the rod and band by ``rss_signal``.

    Returns (design, points): the best :class:`DesignPoint`, None if no point could be
    measured at every frequency, and every point evaluated (by spacing, then stiffness).
    """
    span = cfg.design_stiffness_span
    done = {}

    def run(pairs):
        new = sorted({(float(s), float(a)) for s, a in pairs} - set(done))
        tasks = [(cfg, theory_cg, _task_wavenumber(cfg, wavenumber), s, a) for s, a in new]
        for (s, a), p in zip(new, executor.map(_design_task, tasks)):
            done[(s, a)] = p
            progress.advance()

    def refine(spacings, centre, width, evaluate=None):
        """Three factors around ``centre`` for each spacing, then the parabolas' vertices
        (kept within [centre - 3 width, centre + 3 width]): evaluated for the ``evaluate``
        spacings whose parabolas predict the lowest RSS (all if None). Returns spacing ->
        the factor to expect the minimum at (the vertex, or the best of the three)."""
        run((s, centre + j * width) for s in spacings for j in (-1, 0, 1))
        expect, predicted = {}, {}
        for s in spacings:
            three = [done[(s, centre + j * width)] for j in (-1, 0, 1)]
            v = _vertex(three)
            if v is not None and v[0] > 0:
                expect[s] = min(max(v[0], centre - 3 * width), centre + 3 * width)
                predicted[s] = v[1]
            else:
                b = min(three, key=lambda p: _value(p, "rss_signal"))
                expect[s], predicted[s] = b.stiffness_factor, _value(b, "rss_signal")
        chosen = sorted(spacings, key=lambda s: predicted[s])[:evaluate]
        run((s, expect[s]) for s in chosen)
        return expect

    grid = sorted({_top(cfg, s) for s in np.linspace(*cfg.design_bracket, cfg.design_points)})
    # only the grid's most promising parabolas have their vertex evaluated: the others serve
    # to interpolate the factor at the counts in between
    expect = refine(grid, 1.0, span, evaluate=GRID_VERTICES)
    best = min(done.values(), key=lambda p: _value(p, "rss_signal"))
    if not math.isfinite(best.rss_signal):
        return None, tuple(sorted(done.values(), key=lambda p: (p.spacing_over_radius, p.stiffness_factor)))
    i = grid.index(best.spacing_over_radius) if best.spacing_over_radius in grid else 0
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    n_lo = dem.row_geometry(cfg.rod, hi, length=cfg.length).particle_count
    n_hi = dem.row_geometry(cfg.rod, lo, length=cfg.length).particle_count
    near = [count_interval(cfg, n)[1] for n in range(n_lo, n_hi + 1, DESIGN_STRIDE)]
    near = [s for s in near if s not in grid]
    # the best stiffness factor varies smoothly with d (the landscape's valley): each count
    # near the best grid point is evaluated once, at the factor interpolated from the grid's
    run((s, float(np.interp(s, grid, [expect[g] for g in grid]))) for s in near)
    for width in (span / 8, span / 64):  # near its minimum RSS is a parabola in alpha
        best = min(done.values(), key=lambda p: _value(p, "rss_signal"))
        refine([best.spacing_over_radius], best.stiffness_factor, width)
    points = tuple(sorted(done.values(), key=lambda p: (p.spacing_over_radius, p.stiffness_factor)))
    best = min(points, key=lambda p: _value(p, "rss_signal"))
    return (best if math.isfinite(best.rss_signal) else None), points


def run_design(cfg: StudyConfig, *, executor=None, progress: bool | None = False):
    """The design alone, for ``cfg``'s rod, length, bursts and time step: (design,
    points) as :func:`design_search` returns them. ``executor``: see
    :func:`pochhammer.study.run_study` (default a process pool, shut down at the end)."""
    import pochhammer as ph

    from ..progress import Progress
    from .executors import make_executor

    if not isinstance(cfg, StudyConfig):
        raise ValueError(f"cfg={cfg!r} must be a pochhammer.study.StudyConfig")
    theory_cg = ph.group_velocity(cfg.rod, np.asarray(cfg.frequencies))
    k_of = _wavenumber_table(cfg)
    own = executor is None
    ex = make_executor() if own else executor
    try:
        with Progress(design_work(cfg), "design", enabled=progress) as prog:
            return design_search(cfg, theory_cg, k_of, ex, prog)
    finally:
        if own:
            ex.shutdown(cancel_futures=True)
