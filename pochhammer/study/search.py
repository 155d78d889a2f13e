"""Beyond the paper: the best spacing (K_n recalibrated at each d), searched honestly over
an integer particle count, and the sensitivity of the ranking to the stiffness calibration.

The row's geometry rule (:func:`dem.row_geometry`) makes the particle count an integer,
N = floor(L/d) + 1, so one count holds for every d in (L/N, L/(N-1)]. Within it the
particles' mass is fixed while the chain's long-wave speed, sqrt(E d N / (rho L)),
grows with d; at the interval's upper end the chain spans the rod exactly, (N-1) d = L, and
one step further N drops by one and the speed falls back by sqrt(1 - 1/N). RSS against d
is therefore a sawtooth of period about d/N, not a smooth function: a golden-section
search on it gives digits that mean nothing. The search instead takes a grid over the
bracket, and around the grid's best point evaluates the particle counts at the upper end
of their intervals (and, for the best count, points inside it): the optimum is a count
and a spacing, the best of every point evaluated, with its interval as its precision.
"""

from __future__ import annotations

import math

import numpy as np

import dem

from .config import StudyConfig, count_interval
from .models import (_task_wavenumber, _worker_wavenumber, model_velocities, reference_velocities,
                     scores, signal_frequencies)
from .results import SearchPoint, SensitivityRow, StudyError

__all__ = ["spacing_search", "sensitivity_rows", "rss_at", "count_interval", "search_work", "METRICS",
           "INTERIOR_PROBES", "COUNT_STRIDE"]

#: The two objectives, the deciding one first: RSS against the extractor run on the
#: theoretical signal (its bias cancels), and RSS against c_g (the paper's).
METRICS = ("rss_signal", "rss")
#: Among the counts near the grid's best, every COUNT_STRIDE-th is evaluated first, then
#: every count within COUNT_STRIDE - 1 of the best of those.
COUNT_STRIDE = 3
#: Points inside the best count's interval evaluated besides its upper end (evenly
#: spaced): they test that the optimum of that count is where the search took it.
INTERIOR_PROBES = 4


def rss_at(cfg: StudyConfig, theory_cg, wavenumber, spacing_over_radius: float,
           contact_stiffness: float) -> SearchPoint:
    """Both RSS (m/s)^2 of the row at one spacing and K_n (NaN if a velocity is missing;
    ``rss_signal`` over :func:`signal_frequencies`), its particle count and velocities (m/s)."""
    mv = model_velocities(cfg, spacing_over_radius, contact_stiffness)
    ref = _reference(cfg, mv.travel_length, wavenumber)
    rss, _, _, rss_signal, _, _ = scores(mv.velocities_m_s, theory_cg, ref,
                                         signal_frequencies(cfg, wavenumber))
    return SearchPoint(spacing_over_radius, mv.particle_count, rss, rss_signal, contact_stiffness,
                       mv.velocities_m_s)


_REFERENCES: dict = {}


def _reference(cfg: StudyConfig, travel_length: float, wavenumber) -> tuple:
    """reference_velocities, remembered per (configuration, travel length) in this process:
    the design and the sensitivity evaluate several stiffnesses at one spacing, and the
    reference depends on the length only."""
    key = (cfg, travel_length)
    if key not in _REFERENCES:
        if len(_REFERENCES) > 4096:
            _REFERENCES.clear()
        _REFERENCES[key] = reference_velocities(cfg, travel_length, wavenumber)[0]
    return _REFERENCES[key]


def _search_task(args) -> SearchPoint:
    """Both RSS of a row at one spacing with K_n calibrated there (picklable for a pool)."""
    cfg, theory, wavenumber, s = args
    wavenumber = _worker_wavenumber(cfg, wavenumber)
    kn = dem.calibrate(cfg.rod, s, length=cfg.length).contact_stiffness
    return rss_at(cfg, theory, wavenumber, s, kn)


def _value(p: SearchPoint, metric: str) -> float:
    v = getattr(p, metric)
    return v if math.isfinite(v) else math.inf


def _run(cfg, theory_cg, wavenumber, spacings, executor, progress) -> list:
    out = []
    wavenumber = _task_wavenumber(cfg, wavenumber)
    for p in executor.map(_search_task, [(cfg, theory_cg, wavenumber, float(s)) for s in spacings]):
        out.append(p)
        progress.advance()
    return out


def _counts_near(cfg: StudyConfig, grid, i: int) -> range:
    """The particle counts whose interval top d = L/(N-1) lies within one grid step of grid
    point i (inside the bracket)."""
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    R = cfg.rod.radius
    # top(N) = L/((N-1) R) falls with N: lo <= top <= hi for N - 1 in [L/(hi R), L/(lo R)]
    first = max(int(math.ceil(cfg.length / (hi * R) - 1e-9)) + 1, 2)
    last = int(math.floor(cfg.length / (lo * R) + 1e-9)) + 1
    return range(first, last + 1)


def _top(cfg: StudyConfig, n: int) -> float:
    return count_interval(cfg, n)[1]


def search_work(cfg: StudyConfig) -> int:
    """About the evaluations :func:`spacing_search` makes (for a progress bar)."""
    R = cfg.rod.radius
    step = (cfg.search_bracket[1] - cfg.search_bracket[0]) / (cfg.search_points - 1)
    lo = max(cfg.search_bracket[0], 1e-9)
    counts = cfg.length / (lo * R) - cfg.length / ((lo + 2 * step) * R) + 2
    return (cfg.search_points + len(METRICS) * (int(counts) // COUNT_STRIDE + 2 * COUNT_STRIDE)
            + INTERIOR_PROBES)


def spacing_search(cfg: StudyConfig, theory_cg, wavenumber, executor, progress):
    """The best spacing under each metric (K_n recalibrated at each d).

    A grid of ``cfg.search_points`` over ``cfg.search_bracket``. Around the best grid point
    of each metric, the particle counts whose interval top d = L/(N-1) lies within one
    grid step: at their tops RSS is a smooth function of N (the sawtooth is gone), so
    every :data:`COUNT_STRIDE`-th count is evaluated, then every count within
    ``COUNT_STRIDE - 1`` of the best of them; last, :data:`INTERIOR_PROBES` points inside
    the best count's interval. Every evaluation goes through ``executor``.

    Returns (grid points, refinement points, optimum, optimum_rss): the optimum is the
    point of smallest ``rss_signal`` among all evaluated, optimum_rss that of smallest
    ``rss`` (each None if no point was measurable at every frequency). Raises
    :class:`StudyError` if no grid spacing gives a measurable RSS.
    """
    grid = np.linspace(*cfg.search_bracket, cfg.search_points)
    rows = _run(cfg, theory_cg, wavenumber, grid, executor, progress)
    if not any(math.isfinite(p.rss) or math.isfinite(p.rss_signal) for p in rows):
        missing = min(int(np.sum(~np.isfinite(np.asarray(r.velocities_m_s, dtype=float)))) for r in rows)
        raise StudyError(f"no spacing of the search grid {cfg.search_bracket[0]:g}R.."
                         f"{cfg.search_bracket[1]:g}R gave a measurable RSS: at every one at least "
                         f"{missing} of {len(cfg.frequencies)} velocities could not be measured "
                         "(see the flags of the models' velocities)")
    regions = {}
    for metric in METRICS:
        vals = [_value(p, metric) for p in rows]
        if math.isfinite(min(vals)):
            regions[metric] = _counts_near(cfg, grid, int(np.argmin(vals)))
    done = {p.spacing_over_radius: p for p in rows}

    def run(spacings):
        new = sorted(set(spacings) - set(done))
        for p in _run(cfg, theory_cg, wavenumber, new, executor, progress):
            done[p.spacing_over_radius] = p

    run(_top(cfg, n) for r in regions.values() for n in r[::COUNT_STRIDE])
    near = []
    for metric, r in regions.items():
        tops = [done[_top(cfg, n)] for n in r if _top(cfg, n) in done]
        if tops:
            best_n = min(tops, key=lambda p: _value(p, metric)).particle_count
            near += [_top(cfg, n) for n in range(best_n - COUNT_STRIDE + 1, best_n + COUNT_STRIDE)
                     if n in r]
    run(near)
    best = min(done.values(), key=lambda p: _value(p, METRICS[0]))
    if math.isfinite(best.rss_signal):
        lo, hi = count_interval(cfg, best.particle_count)
        run(lo + (hi - lo) * (j + 1) / (INTERIOR_PROBES + 1) for j in range(INTERIOR_PROBES))
    grid_set = {p.spacing_over_radius for p in rows}
    refined = sorted((p for s, p in done.items() if s not in grid_set), key=lambda p: p.spacing_over_radius)
    every = list(done.values())
    optimum = min(every, key=lambda p: _value(p, "rss_signal"))
    optimum_rss = min(every, key=lambda p: _value(p, "rss"))
    return (tuple(rows), tuple(refined),
            optimum if math.isfinite(optimum.rss_signal) else None,
            optimum_rss if math.isfinite(optimum_rss.rss) else None)


def _sensitivity_task(args) -> SensitivityRow:
    cfg, theory_cg, wavenumber, s, kn, dlt = args
    wavenumber = _worker_wavenumber(cfg, wavenumber)
    p = rss_at(cfg, theory_cg, wavenumber, s, kn * (1 + dlt))
    return SensitivityRow(s, dlt, p.rss, p.rss_signal)


def sensitivity_rows(cfg: StudyConfig, theory_cg, wavenumber, calibrated: dict, executor,
                     progress) -> tuple:
    """Both RSS of each study spacing with its calibrated K_n changed by each of
    ``cfg.sensitivity`` (relative), evaluated through ``executor``. ``calibrated``:
    spacing -> K_n already known."""
    tasks = []
    wavenumber = _task_wavenumber(cfg, wavenumber)
    for s in cfg.spacings:
        kn = calibrated.get(s) or dem.calibrate(cfg.rod, s, length=cfg.length).contact_stiffness
        tasks += [(cfg, theory_cg, wavenumber, s, kn, dlt) for dlt in cfg.sensitivity]
    out = []
    for row in executor.map(_sensitivity_task, tasks):
        out.append(row)
        progress.advance()
    return tuple(out)
