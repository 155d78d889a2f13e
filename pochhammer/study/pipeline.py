"""The study (Knak et al. 2022) reproduced, and taken further: ``run_study``.

For each particle spacing, stiffness source (published E_c, or K_n calibrated by an exact
tensile test) and interaction rule (nearest neighbours; geometric contacts where they
differ): the far-end velocity of the DEM row for tone bursts at each frequency (one
impulse response per model, convolved with every burst: exact for the integrator),
peak-to-peak velocities in windows that follow from theory, and two RSS: against the
Pochhammer-Chree L(0,1) group velocity (the paper's) and against the extractor run on the
theoretical signal (``rss_signal``, free of the extractor's bias). Beyond the study: a
search over the spacing particle count by count, the sensitivity of the ranking to the
stiffness calibration, the two-parameter design, and PCC against theoretical signals.
"""

from __future__ import annotations

import queue
import threading

import numpy as np

import pochhammer as ph
import signals as sg

from ..progress import Progress
from .config import StudyConfig
from .design import design_search, design_work
from .executors import make_executor
from .models import (_task_wavenumber, _wavenumber_table, _worker_wavenumber, band_velocities,
                     model_interactions, model_properties, model_velocities, reference_velocities,
                     rod_window, scores, signal_frequencies, theory_signals)
from .plots import DESIGN_PLOTS, MODEL_PLOTS, SEARCH_PLOTS, render_plots
from .report import check_out_dir, print_tables, write_outputs
from .results import ModelResult, StudyResult
from .search import search_work, sensitivity_rows, spacing_search

__all__ = ["run_study", "theory_velocities"]


def _model_task(args) -> ModelResult:
    """One (spacing, source, interaction) model, scored: its properties (stiffness
    calibrated if asked, both readings of E_DEM), signals, velocities, both RSS and PCC
    (picklable for a process pool)."""
    cfg, s, source, interaction, theory_cg, k_of = args
    k_of = _worker_wavenumber(cfg, k_of)
    props = model_properties(cfg.rod, s, source, length=cfg.length, interaction=interaction)
    mv = model_velocities(cfg, s, props.contact_stiffness, keep_signals=True, interaction=interaction)
    return _score(cfg, props, mv, theory_cg, k_of)


def theory_velocities(cfg: StudyConfig, k_of, progress, signals=None) -> tuple:
    """The peak-to-peak extractor run on the theoretical far-end signals over the rod's
    length: what the method itself measures on a rod that obeys Pochhammer-Chree exactly.

    Returns (velocities, flags): m/s per frequency, NaN where the packet could not be
    measured, and the reason ("" where it was). Each speed window comes from the rod's
    L(0,1) group velocity over the burst's band. ``signals``: those signals
    (:func:`theory_signals` over ``cfg.length``) if already made."""
    out = reference_velocities(cfg, cfg.length, k_of, signals)
    progress.advance(len(cfg.frequencies))
    return out


def _score(cfg, props, mv, theory_cg, k_of) -> ModelResult:
    """Both RSS (over every frequency and over the measured ones) and PCC of one model."""
    ref_signals = theory_signals(cfg, mv.travel_length, k_of)
    ref_v, ref_flags = reference_velocities(cfg, mv.travel_length, k_of, ref_signals)
    step = cfg.decimation
    n = cfg.theory_times.size
    pcc = tuple(sg.pcc(sg.envelope(mv.signals[k][::step][:n]), sg.envelope(ref_signals[k]))
                for k in range(len(cfg.frequencies)))
    rss, rss_m, n_m, rss_s, rss_s_m, n_s = scores(mv.velocities_m_s, theory_cg, ref_v,
                                                  signal_frequencies(cfg, k_of))
    # the second extractor, in the same windows: the cross-spectrum group delay, unbiased
    # against c_g
    gd_v, gd_flags = band_velocities(cfg, mv.times, mv.signals, mv.travel_length, mv.windows)
    rss_g, rss_g_m, n_g = scores(gd_v, theory_cg, theory_cg)[:3]
    # the third: the STFT ridge at the centre frequency (its own bias is the theory row's)
    ri_v, ri_flags = band_velocities(cfg, mv.times, mv.signals, mv.travel_length, mv.windows, "ridge")
    rss_r, rss_r_m, n_r = scores(ri_v, theory_cg, theory_cg)[:3]
    return ModelResult(props.spacing_over_radius, props.stiffness_source, props.contact_stiffness,
                       props.contact_modulus, props.youngs_modulus_dem, mv, rss, rss_m, n_m, pcc,
                       ref_v, ref_flags, rss_s, rss_s_m, n_s, props.interaction,
                       props.youngs_modulus_end_force, ref_signals, gd_v, gd_flags, rss_g, rss_g_m,
                       n_g, ri_v, ri_flags, rss_r, rss_r_m, n_r)


def _tasks(cfg: StudyConfig, theory_cg=None, k_of=None) -> list:
    k_of = _task_wavenumber(cfg, k_of)
    return [(cfg, s, src, rule, theory_cg, k_of) for s in cfg.spacings
            for rule in model_interactions(s, cfg.geometric_contacts) for src in cfg.sources]


def _work_count(cfg: StudyConfig) -> int:
    n_search = (search_work(cfg) + len(cfg.spacings) * len(cfg.sensitivity)) if cfg.search else 0
    return len(_tasks(cfg)) + len(cfg.frequencies) + n_search + (design_work(cfg) if cfg.design else 0)


def run_study(cfg: StudyConfig = StudyConfig(), out_dir=None, *, executor=None,
              progress: bool | None = False, stream=None, overwrite: bool = False) -> StudyResult:
    """Run the study; print its tables to ``stream`` and write its files into ``out_dir``
    (each only if given). ``out_dir`` is checked before any work (see
    :func:`pochhammer.study.check_out_dir`; ``overwrite`` lets it replace a folder that
    holds other files).

    ``executor`` (``map``/``shutdown``) runs the models and the search grid; default a
    process pool, shut down at the end. ``progress``: a bar on stderr (True, or None for
    "when stderr is a terminal"). Files are written into a new folder first, which takes
    ``out_dir``'s place by one rename at the end, so a failed run leaves nothing partial.
    """
    if not isinstance(cfg, StudyConfig):
        raise ValueError(f"cfg={cfg!r} must be a pochhammer.study.StudyConfig")
    if out_dir is not None:
        check_out_dir(out_dir, overwrite=overwrite)  # before any work
    theory_cg = ph.group_velocity(cfg.rod, np.asarray(cfg.frequencies))
    # the theoretical signals' k(omega), on their coarser grid: one L(0,1) trace for all
    k_of = _wavenumber_table(cfg)
    own = executor is None
    ex = make_executor() if own else executor
    plots = None
    with Progress(_work_count(cfg), "reproduce", enabled=progress) as prog:
        try:
            pending = ex.map(_model_task, _tasks(cfg, theory_cg, k_of))  # a pool starts at once
            if out_dir is not None:  # after the pool's workers are forked: none has this thread
                plots = _Plotter()
            # meanwhile, here: the theoretical row, by every extractor on the same signals
            theory_x = theory_signals(cfg, cfg.length, k_of)
            theory_p2p, theory_flags = theory_velocities(cfg, k_of, prog, theory_x)
            rod_windows = [rod_window(cfg, f) for f in cfg.frequencies]
            theory_gd = band_velocities(cfg, cfg.theory_times, theory_x, cfg.length, rod_windows)
            theory_ridge = band_velocities(cfg, cfg.theory_times, theory_x, cfg.length, rod_windows,
                                           "ridge")
            models = []
            for m in pending:
                models.append(m)
                prog.advance()
            models = tuple(models)
            cg = tuple(float(v) for v in theory_cg)
            # each plot is drawn as soon as what it shows is known, while the pool works on
            # the rest; the design runs before the sensitivity so that its landscape is
            # drawn meanwhile too, and the run ends with little left to draw
            if plots is not None:
                plots.draw(StudyResult(cfg, cg, theory_p2p, theory_flags, models, None, None,
                                       (), (), ()), MODEL_PLOTS)
            search_rows, refinement, optimum, optimum_rss, sensitivity = (), (), None, None, ()
            if cfg.search:
                search_rows, refinement, optimum, optimum_rss = spacing_search(cfg, theory_cg, k_of, ex,
                                                                               prog)
                if plots is not None and search_rows:
                    plots.draw(StudyResult(cfg, cg, theory_p2p, theory_flags, models, optimum,
                                           optimum_rss, search_rows, refinement, ()), SEARCH_PLOTS)
            design, design_points = None, ()
            if cfg.design:
                design, design_points = design_search(cfg, theory_cg, k_of, ex, prog)
                if plots is not None and design_points:
                    plots.draw(StudyResult(cfg, cg, theory_p2p, theory_flags, models, None, None,
                                           (), (), (), design, design_points), DESIGN_PLOTS)
            if cfg.search:
                calibrated = {m.spacing_over_radius: m.contact_stiffness for m in models
                              if m.stiffness_source == "calibrated" and m.interaction == "nearest"}
                sensitivity = sensitivity_rows(cfg, theory_cg, k_of, calibrated, ex, prog)
        except BaseException:
            if own:  # interrupted or failed: drop the queued work, do not wait for it
                ex.shutdown(wait=True, cancel_futures=True)
                own = False
            if plots is not None:  # a daemon thread still drawing when the interpreter
                plots.finish()     # exits aborts it (SIGABRT): let it end first
            raise
        finally:
            if own:
                ex.shutdown()
    result = StudyResult(cfg, cg, theory_p2p, theory_flags, models,
                         optimum, optimum_rss, search_rows, refinement, sensitivity, design,
                         design_points, *theory_gd, *theory_ridge)
    if stream is not None:
        print_tables(result, stream)
    if out_dir is not None:
        write_outputs(result, out_dir, overwrite=overwrite, rendered=plots.join())
    return result


class _Plotter(threading.Thread):
    """Draws the study's plots in a thread of this process (which otherwise only waits
    while the pool works). Jobs (a StudyResult complete enough for the named plots) are
    drawn one at a time, in the order given (matplotlib is not thread-safe); join()
    returns {file name: PNG bytes} of every job, or raises the first job's exception."""

    def __init__(self):
        super().__init__(daemon=True)
        self._jobs = queue.SimpleQueue()
        self._rendered, self._error = {}, None
        self.start()

    def draw(self, result, names) -> None:
        self._jobs.put((result, names))

    def run(self):
        while (job := self._jobs.get()) is not None:
            if self._error is None:  # after a failure the rest is not drawn
                try:
                    self._rendered.update(render_plots(*job))
                except BaseException as exc:  # handed to the caller by join()
                    self._error = exc

    def join(self, timeout=None):
        self._jobs.put(None)
        super().join(timeout)
        if self._error is not None:
            raise self._error
        return self._rendered

    def finish(self) -> None:
        """Wait for the queued plots to end, whatever they raised (the caller is failing)."""
        self._jobs.put(None)
        super().join()
