"""The study's typed results: frozen values with documented fields, written as JSON.

Every velocity is in m/s, every RSS in (m/s)^2, stiffness in N/m, moduli in Pa. A
velocity that could not be measured is NaN (``null`` in JSON) with its reason in
``flags``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .config import StudyConfig, count_interval

__all__ = ["ModelVelocities", "ModelResult", "SearchPoint", "DesignPoint", "SensitivityRow", "StudyResult",
           "StudyError", "json_safe"]


def _finite_first(v: float) -> tuple:
    return (not math.isfinite(v), v)


def _point(p) -> dict | None:
    """A search point as study.json writes it (None for no point)."""
    if p is None:
        return None
    return dict(spacing_over_radius=p.spacing_over_radius, particle_count=p.particle_count,
                rss=p.rss, rss_signal=p.rss_signal, contact_stiffness=p.contact_stiffness,
                velocities_m_s=list(p.velocities_m_s))


class StudyError(RuntimeError):
    """The study cannot give the result asked for (e.g. no searched spacing could be measured)."""


def rod_dict(rod) -> dict:
    """The rod's material and radius as study.json and the design's JSON write them (SI)."""
    return dict(radius_m=rod.radius, density_kg_m3=rod.density, youngs_modulus_pa=rod.youngs_modulus,
                poisson_ratio=rod.poisson_ratio)


def json_safe(obj):
    """Plain Python for JSON: tuples and arrays as lists, non-finite floats as None."""
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [json_safe(v) for v in obj]
    return obj


@dataclass(frozen=True, eq=False)
class ModelVelocities:
    """Peak-to-peak velocities of one DEM row at each frequency.

    Attributes
    ----------
    velocities_m_s : tuple of float
        One per frequency of the study; NaN where not measured.
    flags : tuple of str
        Why a velocity was not measured ("" where it was).
    travel_length : float
        Source-to-sensor distance (N - 1) d, m.
    particle_count : int
    particle_density : float
        rho_p, kg/m^3.
    signals : ndarray (n_frequencies, steps + 1) or None
        Far-end velocity, m/s, kept only when asked (for PCC and plots).
    times : ndarray (steps + 1,) or None
        Their time base, s.
    windows : tuple
        Each frequency's speed window (c_min, c_max), m/s, from the chain's dispersion
        (:func:`pochhammer.study.chain_window`), or the reason there is none.
    """

    velocities_m_s: tuple
    flags: tuple
    travel_length: float
    particle_count: int
    particle_density: float
    signals: np.ndarray | None = field(default=None, repr=False)
    times: np.ndarray | None = field(default=None, repr=False)
    windows: tuple = field(default=(), repr=False)


@dataclass(frozen=True, eq=False)
class ModelResult:
    """One (spacing, stiffness source) model of the study.

    Attributes
    ----------
    spacing_over_radius : float
        d / R.
    stiffness_source : {"published", "calibrated"}
    contact_stiffness : float
        K_n, N/m.
    contact_modulus : float
        E_c = K_n / R, Pa.
    youngs_modulus_dem : float
        E_DEM of the simulated tensile test, Pa.
    velocities : ModelVelocities
    rss : float
        Sum over every frequency of (v - c_g)^2, (m/s)^2 (the paper's metric); NaN if a
        velocity is missing.
    rss_measured : float
        The same over the measured frequencies only, (m/s)^2.
    frequencies_measured : int
        How many frequencies ``rss_measured`` is taken over.
    pcc : tuple of float
        PCC of the envelopes of the DEM and theoretical far-end signals per frequency.
    reference_velocities_m_s : tuple of float
        The extractor run on the rod's theoretical signal over this row's travel length
        and burst (NaN where it could not be measured).
    reference_flags : tuple of str
        Why a reference velocity was not measured ("" where it was).
    rss_signal : float
        Sum of (v - reference)^2, (m/s)^2, over the frequencies at which the extractor can
        measure the rod's theoretical signal (all for the paper's rod;
        ``signal_frequencies_hz`` in study.json): the extractor's own bias cancels; NaN if
        a velocity on either side is missing there.
    rss_signal_measured : float
        The same over the frequencies measured on both sides, (m/s)^2.
    frequencies_signal_measured : int
        How many frequencies ``rss_signal_measured`` is taken over.
    interaction : {"nearest", "geometric"}
        The row's contacts (:func:`dem.study_row`).
    youngs_modulus_end_force : float
        E_DEM read from the end particle's force under a homogeneous strain, Pa
        (:func:`dem.end_force_modulus`); equal to ``youngs_modulus_dem`` for nearest
        neighbours.
    reference_signals : ndarray (n_frequencies, n_theory_times) or None
        The rod's theoretical far-end signals over this row's travel length, on
        ``config.theory_times`` (for PCC and plots; not written to JSON).
    velocities_group_delay_m_s, flags_group_delay : tuple
        The same signals measured by the cross-spectrum group delay
        (:func:`signals.group_delay_velocity`, unbiased against c_g to about 0.5 m/s on the
        paper's rod), NaN with its reason where not measured.
    rss_group_delay, rss_group_delay_measured : float
        Their RSS against c_g over every frequency (NaN if one is missing) and over the
        measured ones, (m/s)^2; ``frequencies_group_delay_measured`` counts the latter.
    velocities_ridge_m_s, flags_ridge, rss_ridge, rss_ridge_measured, frequencies_ridge_measured
        The same by the STFT ridge (:func:`signals.ridge_velocity`), whose own bias
        against c_g is the theoretical row's (``theory_ridge_m_s``).
    """

    spacing_over_radius: float
    stiffness_source: str
    contact_stiffness: float
    contact_modulus: float
    youngs_modulus_dem: float
    velocities: ModelVelocities
    rss: float
    rss_measured: float
    frequencies_measured: int
    pcc: tuple
    reference_velocities_m_s: tuple
    reference_flags: tuple
    rss_signal: float
    rss_signal_measured: float
    frequencies_signal_measured: int
    interaction: str = "nearest"
    youngs_modulus_end_force: float = math.nan
    reference_signals: np.ndarray | None = field(default=None, repr=False)
    velocities_group_delay_m_s: tuple = ()
    flags_group_delay: tuple = ()
    rss_group_delay: float = math.nan
    rss_group_delay_measured: float = math.nan
    frequencies_group_delay_measured: int = 0
    velocities_ridge_m_s: tuple = ()
    flags_ridge: tuple = ()
    rss_ridge: float = math.nan
    rss_ridge_measured: float = math.nan
    frequencies_ridge_measured: int = 0

    @property
    def label(self) -> str:
        """The model in a few words for tables and plots, e.g. "0.95R published geometric"."""
        return (f"{self.spacing_over_radius:.3g}R {self.stiffness_source}"
                + (" geometric" if self.interaction != "nearest" else ""))

    def to_dict(self, frequencies_hz) -> dict:
        v = self.velocities
        return dict(velocities_m_s=list(v.velocities_m_s), flags=list(v.flags),
                    travel_length=v.travel_length, particle_count=v.particle_count,
                    particle_density=v.particle_density,
                    spacing_over_radius=self.spacing_over_radius,
                    stiffness_source=self.stiffness_source, interaction=self.interaction,
                    contact_stiffness=self.contact_stiffness, contact_modulus=self.contact_modulus,
                    youngs_modulus_dem=self.youngs_modulus_dem,
                    youngs_modulus_end_force=self.youngs_modulus_end_force,
                    frequencies_hz=[float(f) for f in frequencies_hz], rss=self.rss,
                    rss_measured=self.rss_measured, frequencies_measured=self.frequencies_measured,
                    pcc=list(self.pcc),
                    reference_velocities_m_s=list(self.reference_velocities_m_s),
                    reference_flags=list(self.reference_flags), rss_signal=self.rss_signal,
                    rss_signal_measured=self.rss_signal_measured,
                    frequencies_signal_measured=self.frequencies_signal_measured,
                    velocities_group_delay_m_s=list(self.velocities_group_delay_m_s),
                    flags_group_delay=list(self.flags_group_delay),
                    rss_group_delay=self.rss_group_delay,
                    rss_group_delay_measured=self.rss_group_delay_measured,
                    frequencies_group_delay_measured=self.frequencies_group_delay_measured,
                    velocities_ridge_m_s=list(self.velocities_ridge_m_s),
                    flags_ridge=list(self.flags_ridge), rss_ridge=self.rss_ridge,
                    rss_ridge_measured=self.rss_ridge_measured,
                    frequencies_ridge_measured=self.frequencies_ridge_measured)


@dataclass(frozen=True)
class SearchPoint:
    """One spacing of the search, K_n calibrated there: its particle count, both RSS
    (m/s)^2 over every frequency (NaN if a velocity is missing), K_n (N/m), velocities
    (m/s)."""

    spacing_over_radius: float
    particle_count: int
    rss: float
    rss_signal: float
    contact_stiffness: float
    velocities_m_s: tuple


@dataclass(frozen=True)
class DesignPoint:
    """One (spacing, K_n) of the two-parameter design: d/R, particle count, K_n (N/m), its
    factor over the calibrated K_n at that d, the chain's tensile E_DEM (Pa), both RSS
    (m/s)^2 over every frequency (NaN if a velocity is missing), velocities (m/s)."""

    spacing_over_radius: float
    particle_count: int
    contact_stiffness: float
    stiffness_factor: float
    youngs_modulus_dem: float
    rss: float
    rss_signal: float
    velocities_m_s: tuple


@dataclass(frozen=True)
class SensitivityRow:
    """Both RSS (m/s)^2 of a spacing whose calibrated K_n is changed by
    ``youngs_modulus_change`` (relative, so E_DEM changes by the same fraction)."""

    spacing_over_radius: float
    youngs_modulus_change: float
    rss: float
    rss_signal: float


@dataclass(frozen=True, eq=False)
class StudyResult:
    """Everything the study found; :meth:`to_dict` is what ``study.json`` holds.

    Attributes
    ----------
    config : StudyConfig
    theory_group_velocity_m_s : tuple of float
        Pochhammer-Chree L(0,1) group velocity at each frequency.
    theory_peak_to_peak_m_s : tuple of float
        The extractor run on the theoretical signals (its own bias against c_g); NaN where
        the packet could not be measured.
    theory_flags : tuple of str
        Why a theoretical velocity was not measured ("" where it was).
    models : tuple of ModelResult
    optimum : SearchPoint or None
        The best spacing of the search by ``rss_signal`` (None without ``config.search``,
        or if no point was measurable at every frequency).
    optimum_rss : SearchPoint or None
        The best by ``rss`` (the paper's metric), for comparison.
    spacing_search : tuple of SearchPoint
        The search grid.
    search_refinement : tuple of SearchPoint
        The points evaluated around the grid's best (particle counts' upper ends, and
        points inside the optimum's count), by spacing.
    sensitivity : tuple of SensitivityRow
    design : DesignPoint or None
        The best chain with K_n free as well as d, by ``rss_signal`` (None without
        ``config.design`` or if nothing could be measured).
    design_points : tuple of DesignPoint
        Every (d, K_n) the design evaluated: its RSS landscape.
    theory_group_delay_m_s, theory_group_delay_flags : tuple
        The cross-spectrum group delay on the theoretical signals over the rod's length
        (its own bias against c_g), NaN with its reason where not measured.
    theory_ridge_m_s, theory_ridge_flags : tuple
        The same by the STFT ridge.
    """

    config: StudyConfig
    theory_group_velocity_m_s: tuple
    theory_peak_to_peak_m_s: tuple
    theory_flags: tuple
    models: tuple
    optimum: SearchPoint | None
    optimum_rss: SearchPoint | None
    spacing_search: tuple
    search_refinement: tuple
    sensitivity: tuple
    design: DesignPoint | None = None
    design_points: tuple = ()
    theory_group_delay_m_s: tuple = ()
    theory_group_delay_flags: tuple = ()
    theory_ridge_m_s: tuple = ()
    theory_ridge_flags: tuple = ()

    @property
    def signal_frequencies_hz(self) -> tuple:
        """The frequencies (Hz) at which the extractor measured the theoretical signal: those
        ``rss_signal`` is taken over (:func:`pochhammer.study.signal_frequencies`)."""
        return tuple(f for f, v in zip(self.config.frequencies, self.theory_peak_to_peak_m_s)
                     if math.isfinite(v))

    @property
    def extractor_bias_m_s(self) -> tuple:
        """Extractor on theory minus c_g, per frequency, m/s."""
        return tuple(float(a - b) for a, b in zip(self.theory_peak_to_peak_m_s,
                                                  self.theory_group_velocity_m_s))

    def best(self, source: str, metric: str = "rss"):
        """The spacing (d/R) of the smallest ``metric`` ("rss" or "rss_signal") among the
        models of ``source`` with nearest-neighbour contacts (the study's rows)."""
        if metric not in ("rss", "rss_signal"):
            raise ValueError(f"metric={metric!r} must be 'rss' or 'rss_signal'")
        ranked = sorted((m for m in self.models if m.stiffness_source == source
                         and m.interaction == "nearest"),
                        key=lambda m: (not math.isfinite(getattr(m, metric)), getattr(m, metric)))
        return ranked[0].spacing_over_radius if ranked else None

    def sensitivity_ranking(self, metric: str = "rss") -> dict:
        """For each stiffness change (key "+0.01" etc.), the spacings by increasing
        ``metric``."""
        out = {}
        for dlt in self.config.sensitivity:
            rows = sorted((x for x in self.sensitivity if x.youngs_modulus_change == dlt),
                          key=lambda x: _finite_first(getattr(x, metric)))
            out[f"{dlt:+.2f}"] = [x.spacing_over_radius for x in rows]
        return out

    def model(self, spacing_over_radius: float, source: str,
              interaction: str = "nearest") -> ModelResult:
        """The model of one spacing, stiffness source and interaction; KeyError if not run."""
        for m in self.models:
            if (m.spacing_over_radius == spacing_over_radius and m.stiffness_source == source
                    and m.interaction == interaction):
                return m
        raise KeyError(f"no model {spacing_over_radius}R with {source!r} stiffness and {interaction!r} "
                       "contacts in this study")

    def to_dict(self) -> dict:
        """JSON-ready form (NaN and inf as None), the layout of ``study.json``."""
        cfg = self.config
        out = dict(
            rod=dict(rod_dict(cfg.rod), length_m=cfg.length),
            dt_s=cfg.dt, duration_s=cfg.duration, cycles=cfg.cycles,
            frequencies_hz=list(cfg.frequencies),
            theory_group_velocity_m_s=list(self.theory_group_velocity_m_s),
            theory_peak_to_peak_m_s=list(self.theory_peak_to_peak_m_s),
            theory_flags=list(self.theory_flags),
            theory_group_delay_m_s=list(self.theory_group_delay_m_s),
            theory_group_delay_flags=list(self.theory_group_delay_flags),
            theory_ridge_m_s=list(self.theory_ridge_m_s),
            theory_ridge_flags=list(self.theory_ridge_flags),
            signal_frequencies_hz=list(self.signal_frequencies_hz),
            extractor_bias_m_s=list(self.extractor_bias_m_s),
            models=[m.to_dict(cfg.frequencies) for m in self.models],
            optimum=self._optimum_dict(self.optimum),
            optimum_rss=self._optimum_dict(self.optimum_rss),
            spacing_search=[_point(p) for p in self.spacing_search],
            search_refinement=[_point(p) for p in self.search_refinement],
            sensitivity=[dict(spacing_over_radius=r.spacing_over_radius,
                              youngs_modulus_change=r.youngs_modulus_change, rss=r.rss,
                              rss_signal=r.rss_signal)
                         for r in self.sensitivity],
            sensitivity_ranking=self.sensitivity_ranking("rss") if cfg.search else {},
            sensitivity_ranking_signal=self.sensitivity_ranking("rss_signal") if cfg.search else {},
        )
        out["design"] = self._optimum_dict(self.design)
        if out["design"] is not None:
            out["design"].update(stiffness_factor=self.design.stiffness_factor,
                                 youngs_modulus_dem=self.design.youngs_modulus_dem)
        out["design_points"] = [dict(spacing_over_radius=p.spacing_over_radius,
                                     particle_count=p.particle_count,
                                     contact_stiffness=p.contact_stiffness,
                                     stiffness_factor=p.stiffness_factor,
                                     youngs_modulus_dem=p.youngs_modulus_dem, rss=p.rss,
                                     rss_signal=p.rss_signal) for p in self.design_points]
        for src in cfg.sources:
            out[f"best_{src}"] = self.best(src)
            out[f"best_{src}_signal"] = self.best(src, "rss_signal")
        return json_safe(out)

    def _optimum_dict(self, p) -> dict | None:
        d = _point(p)
        if d is not None:
            d["spacing_interval_over_radius"] = list(count_interval(self.config, p.particle_count))
        return d
