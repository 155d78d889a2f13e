"""One model of the study: a row's stiffness (published or calibrated), its far-end
signals for every burst, and their peak-to-peak velocities."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

import dem
import pochhammer as ph
import signals as sg

from .. import knak2022
from .._rod import Rod
from .config import StudyConfig
from .results import ModelVelocities

__all__ = ["STIFFNESS_SOURCES", "model_stiffness", "ModelProperties", "properties_table",
           "model_properties", "model_interactions",
           "model_velocities", "measure", "rod_window", "chain_window", "theory_signals",
           "reference_velocities", "scores", "signal_frequencies", "band_velocities", "BAND_METHODS"]

#: The two sources of a row's contact stiffness.
STIFFNESS_SOURCES = ("published", "calibrated")


def model_stiffness(rod: Rod, spacing_over_radius: float, source: str, *, length: float,
                    modulus: bool = True, interaction: str = "nearest"):
    """K_n (N/m) of the row from a stiffness source, and its tensile E_DEM (Pa).

    ``source`` "published": K_n = E_c R with the paper's E_c
    (:func:`pochhammer.knak2022.published_contact_modulus`, which refuses another rod and
    unlisted spacings); "calibrated": K_n from :func:`dem.calibrate`. E_DEM comes from the
    exact tensile test (:func:`dem.tensile_test`; for "calibrated", the calibration's
    own); with ``modulus=False`` a published row's test is skipped and None is returned
    in its place. ``interaction``: see :func:`dem.study_row`.
    """
    if source not in STIFFNESS_SOURCES:
        raise ValueError(f"source={source!r} must be one of {STIFFNESS_SOURCES}")
    if source == "calibrated":
        cal = dem.calibrate(rod, spacing_over_radius, length=length, interaction=interaction)
        return cal.contact_stiffness, cal.youngs_modulus_dem
    kn = knak2022.published_contact_modulus(spacing_over_radius, rod=rod) * rod.radius
    if not modulus:
        return kn, None
    scene = dem.study_row(rod, spacing_over_radius, contact_stiffness=kn, length=length,
                          interaction=interaction)
    return kn, dem.tensile_test(scene).youngs_modulus


def model_interactions(spacing_over_radius: float, geometric_contacts: bool) -> tuple:
    """The interaction rules a spacing is run with: nearest neighbours, and (if asked)
    geometric contacts where they differ, i.e. where second neighbours touch (d <= R)."""
    if geometric_contacts and dem.row_neighbours(spacing_over_radius, "geometric") > 1:
        return ("nearest", "geometric")
    return ("nearest",)


@dataclass(frozen=True)
class ModelProperties:
    """A row's properties (the paper's Table 1 columns): N, rho_p (kg/m^3), K_n (N/m),
    E_c (Pa), E_DEM (Pa) read two ways, and the long-wave oracle K_n d / (pi R^2) (Pa).

    ``youngs_modulus_dem`` is the tensile test's (equilibrium: the force every contact
    across a section carries); ``youngs_modulus_end_force`` the end particle's force
    under a homogeneous strain (:func:`dem.end_force_modulus`). They agree for nearest
    neighbours; with geometric contacts below d = R they do not."""

    spacing_over_radius: float
    stiffness_source: str
    interaction: str
    particle_count: int
    particle_density: float
    contact_stiffness: float
    contact_modulus: float
    youngs_modulus_dem: float
    youngs_modulus_end_force: float
    youngs_modulus_long_wave: float


def model_properties(rod: Rod, spacing_over_radius: float, source: str, *, length: float,
                     interaction: str = "nearest") -> ModelProperties:
    """The :class:`ModelProperties` of one row."""
    g = dem.row_geometry(rod, spacing_over_radius, length=length)
    kn, e = model_stiffness(rod, spacing_over_radius, source, length=length, interaction=interaction)
    scene = dem.study_row(rod, spacing_over_radius, contact_stiffness=kn, length=length,
                          interaction=interaction)
    return ModelProperties(spacing_over_radius, source, interaction, g.particle_count,
                           g.particle_density, kn, kn / g.radius, e, dem.end_force_modulus(scene),
                           dem.long_wave_modulus(kn, g.spacing, g.radius))


def properties_table(rod: Rod, spacings, *, length: float, geometric_contacts: bool = True) -> tuple:
    """Per spacing, the calibrated row and (where the paper lists the spacing) the
    published one, each with nearest neighbours and (``geometric_contacts``, where they
    differ) geometric contacts: a tuple of :class:`ModelProperties`."""
    rows = []
    for s in spacings:
        for interaction in model_interactions(s, geometric_contacts):
            for source in ("calibrated", "published"):
                if source == "published" and s not in knak2022.PUBLISHED_CONTACT_MODULUS:
                    continue
                rows.append(model_properties(rod, s, source, length=length, interaction=interaction))
    return tuple(rows)


def _window(cfg: StudyConfig, group_velocity, frequency: float):
    """The speed window (c_min, c_max) m/s of the burst at ``frequency`` in a medium of this
    group velocity, or the reason (str) no window can be measured."""
    try:
        return sg.speed_window(group_velocity, frequency, cycles=cfg.cycles, level=cfg.band_level,
                               margin=cfg.speed_margin)
    except sg.PacketError as exc:
        return str(exc)


@lru_cache(maxsize=4096)
def _rod_window(cfg: StudyConfig, frequency: float):
    # cached: the rod's windows do not depend on the travel length, and every model's
    # reference signal (and every search point's) needs them

    def rod_cg(freq):
        return ph.group_velocity(cfg.rod, freq)

    return _window(cfg, rod_cg, frequency)


def rod_window(cfg: StudyConfig, frequency: float):
    """Speed window (m/s) of the burst at ``frequency`` in the rod, from its L(0,1) group
    velocity over the band; or the reason (str) it cannot be measured."""
    return _rod_window(cfg, float(frequency))


def chain_window(cfg: StudyConfig, row: dem.StudyRow, contact_stiffness: float, frequency: float,
                 interaction: str = "nearest"):
    """Speed window (m/s) of the burst at ``frequency`` in a DEM row, from the chain's own
    group velocity (:func:`dem.chain_group_velocity`, its springs reaching as far as
    ``interaction`` makes them); or the reason (str) it cannot be measured (e.g. the
    chain's cutoff inside the band)."""
    reach = dem.row_neighbours(row.spacing_over_radius, interaction)

    def chain_cg(freq):
        return dem.chain_group_velocity(freq, spacing=row.spacing, contact_stiffness=contact_stiffness,
                                        particle_mass=row.particle_mass, neighbours=reach)

    return _window(cfg, chain_cg, frequency)


def measure(cfg: StudyConfig, t, x, travel_length: float, frequency: float, window,
            envelope_of_x=None) -> sg.PeakToPeak:
    """The peak-to-peak velocity of one far-end signal in ``window`` (from
    :func:`rod_window` or :func:`chain_window`); a window that is a reason gives a flagged
    result with that reason, not a number. ``envelope_of_x``: see
    :func:`signals.peak_to_peak_velocity`."""
    if isinstance(window, str):
        return sg.PeakToPeak(math.nan, math.nan, math.nan, False, window)
    return sg.peak_to_peak_velocity(t, x, travel_length, speed_range=window,
                                    delay=cfg.cycles / (2 * frequency), frequency=frequency,
                                    envelope_of_x=envelope_of_x)


def theory_signals(cfg: StudyConfig, travel_length: float, wavenumber) -> np.ndarray:
    """The rod's theoretical far-end signals (L(0,1), echoes included) over
    ``travel_length`` (m) for every burst of ``cfg``: (n_frequencies, n_times) on
    ``cfg.theory_times``. ``wavenumber``: :func:`signals.l01_wavenumber_table`."""
    return sg.theoretical_signals(cfg.rod, cfg.theory_times, cfg.frequencies, travel_length,
                                  cycles=cfg.cycles, wavenumber=wavenumber)


def reference_velocities(cfg: StudyConfig, travel_length: float, wavenumber, signals=None) -> tuple:
    """The extractor run on the rod's theoretical signals over ``travel_length``: what the
    method itself measures on a rod that obeys Pochhammer-Chree exactly, for that length
    and burst (the reference of ``rss_signal``, in which the extractor's bias cancels).

    Returns (velocities m/s, flags); ``signals`` (from :func:`theory_signals`) if known."""
    t = cfg.theory_times
    x = theory_signals(cfg, travel_length, wavenumber) if signals is None else signals
    env = sg.envelope(x, axis=-1)  # every signal's in one call
    out = [measure(cfg, t, x[k], travel_length, f, rod_window(cfg, f), env[k])
           for k, f in enumerate(cfg.frequencies)]
    return tuple(r.velocity for r in out), tuple(r.reason for r in out)


def model_velocities(cfg: StudyConfig, spacing_over_radius: float, contact_stiffness: float, *,
                     keep_signals: bool = False, interaction: str = "nearest") -> ModelVelocities:
    """Peak-to-peak velocities (m/s) of one DEM row of ``cfg.rod`` at ``cfg.frequencies``.

    The far-end velocity comes from one impulse response per row, convolved with every
    burst (:func:`dem.burst_response`: exact for the integrator); with ``keep_signals``
    the signals are kept in the result. Each speed window comes from the chain's own
    dispersion over the burst's band (:func:`chain_window`). ``interaction``: see
    :func:`dem.study_row`.
    """
    g = dem.row_geometry(cfg.rod, spacing_over_radius, length=cfg.length)
    n = g.particle_count
    scene = dem.study_row(cfg.rod, spacing_over_radius, contact_stiffness=contact_stiffness,
                          length=cfg.length, sensors=(dem.Sensor(n - 1, "velocity"),),
                          interaction=interaction)
    sig = dem.burst_response(scene, cfg.frequencies, dt=cfg.dt, duration=cfg.duration,
                             cycles=cfg.cycles)[:, :, 0]
    t = np.arange(sig.shape[1]) * cfg.dt
    travel = (n - 1) * g.spacing
    env = sg.envelope(sig, axis=-1)  # every signal's in one call
    windows = tuple(chain_window(cfg, g, contact_stiffness, f, interaction) for f in cfg.frequencies)
    out = [measure(cfg, t, sig[k], travel, f, windows[k], env[k]) for k, f in enumerate(cfg.frequencies)]
    return ModelVelocities(tuple(r.velocity for r in out), tuple(r.reason for r in out), travel, n,
                           g.particle_density, sig if keep_signals else None,
                           t if keep_signals else None, windows)


#: The band extractors run beside the peak-to-peak one on every model's signals.
BAND_METHODS = ("group_delay", "ridge")


def band_velocities(cfg: StudyConfig, t, signals, travel_length: float, windows,
                    method: str = "group_delay") -> tuple:
    """Each far-end signal (one row per frequency of ``cfg``) measured in its window (from
    :func:`rod_window` or :func:`chain_window`; a reason there gives a flagged result) by
    the cross-spectrum group delay (:func:`signals.group_delay_velocity`) or the STFT
    ridge (:func:`signals.ridge_velocity`): (velocities m/s, flags)."""
    if method not in BAND_METHODS:
        raise ValueError(f"method={method!r} must be one of {', '.join(map(repr, BAND_METHODS))}")
    vel, flags = [], []
    for k, (f, w) in enumerate(zip(cfg.frequencies, windows)):
        if isinstance(w, str):
            vel.append(math.nan)
            flags.append(w)
            continue
        if method == "group_delay":
            g = sg.group_delay_velocity(t, signals[k], travel_length, speed_range=w, frequency=f,
                                        cycles=cfg.cycles, level=cfg.band_level)
        else:
            g = sg.ridge_velocity(t, signals[k], travel_length, speed_range=w, frequency=f,
                                  cycles=cfg.cycles)
        vel.append(g.velocity if g.ok else math.nan)
        flags.append(g.reason)
    return tuple(vel), tuple(flags)


_WAVENUMBER_TABLES: dict = {}


def _wavenumber_table(cfg: StudyConfig) -> sg.WavenumberTable:
    """The rod's L(0,1) k(omega) on the theoretical signals' grid
    (:func:`signals.l01_wavenumber_table` over ``cfg.theory_times``: one trace), made
    once per configuration in each process."""
    if cfg not in _WAVENUMBER_TABLES:
        if len(_WAVENUMBER_TABLES) >= 16:
            _WAVENUMBER_TABLES.clear()
        _WAVENUMBER_TABLES[cfg] = sg.l01_wavenumber_table(cfg.rod, cfg.theory_times)
    return _WAVENUMBER_TABLES[cfg]


def _task_wavenumber(cfg: StudyConfig, wavenumber):
    """What a task for a worker carries as ``wavenumber``: None for the table
    :func:`_wavenumber_table` made for ``cfg`` here (the worker takes its own, the same: a
    forked worker has this process's, another makes it once), else the table itself.
    The table is 120 kB; sent with each of a study's 125 tasks, it filled the pool's pipe,
    so a worker waited between tasks for the rest of its next task, written by a thread
    of this process that waits for the GIL while the plots are drawn."""
    return None if wavenumber is _WAVENUMBER_TABLES.get(cfg) else wavenumber


def _worker_wavenumber(cfg: StudyConfig, wavenumber):
    """The table a task carried (:func:`_task_wavenumber`), in the worker."""
    return _wavenumber_table(cfg) if wavenumber is None else wavenumber


_SIGNAL_FREQUENCIES: dict = {}


def signal_frequencies(cfg: StudyConfig, wavenumber) -> np.ndarray:
    """Which of ``cfg.frequencies`` the extractor can measure on the rod's theoretical
    signal over the rod's length (a boolean mask): the frequencies ``rss_signal`` is taken
    over. For the paper's rod, all; for a rod whose L(0,1) disperses strongly in the band,
    the high frequencies drop out for every model alike (their reasons are the theoretical
    row's flags). Cached per configuration in each process."""
    if cfg not in _SIGNAL_FREQUENCIES:
        v, _ = reference_velocities(cfg, cfg.length, wavenumber)
        mask = np.isfinite(np.asarray(v, dtype=float))
        mask.setflags(write=False)
        _SIGNAL_FREQUENCIES[cfg] = mask
    return _SIGNAL_FREQUENCIES[cfg]


def scores(velocities, theory_cg, reference, signal_mask=None) -> tuple:
    """The two RSS of a model's velocities (m/s), (m/s)^2:

    against the group velocity ``theory_cg`` (the paper's metric), over every frequency,
    and against the extractor's own ``reference`` velocities on the theoretical signal
    (``rss_signal``: the extractor's bias cancels), over the frequencies of
    ``signal_mask`` (:func:`signal_frequencies`; default all). Each is NaN if a velocity
    on either side is missing there; each also comes over the frequencies measured on
    both sides, with their count: (rss, rss_measured, n_measured, rss_signal,
    rss_signal_measured, n_signal_measured).
    """
    v = np.asarray(velocities, dtype=float)
    out = []
    masks = (np.ones(v.size, dtype=bool),
             np.ones(v.size, dtype=bool) if signal_mask is None else np.asarray(signal_mask, dtype=bool))
    for ref, mask in zip((np.asarray(theory_cg, dtype=float), np.asarray(reference, dtype=float)), masks):
        ok = np.isfinite(v) & np.isfinite(ref)
        measured = sg.rss(v[ok], ref[ok]) if ok.any() else math.nan
        full = sg.rss(v[mask], ref[mask]) if ok[mask].all() and mask.any() else math.nan
        out += [full, measured, int(ok.sum())]
    return tuple(out)
