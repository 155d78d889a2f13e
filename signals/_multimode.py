"""The signal a load on a rod's end (or section) sends along every propagating mode.

Each mode of the chosen family is weighted by its excitability: the normal-mode
amplitude of :mod:`pochhammer._excitation` (the load's work on the mode over four times
its power), computed from the mode shape at every FFT line of the load's spectrum, and
carried to the sensor with exp(i k z) from the tracer. Backward waves are launched as
their mirror images (energy away from the load); near a cutoff or a zero-group-velocity
point, where a mode's energy lingers (c_g -> 0, the excitability grows without bound),
the lines that would arrive after ``max_delay`` are left out and their share reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import fft as sfft

import pochhammer
from pochhammer.checks import as_float_array, require_positive

from ._analysis import fast_fft_length
from ._propagate import MAX_DROPPED_ENERGY, MAX_LOST_ENERGY, _one_sided_energy

__all__ = ["multimode_response", "MultiModeResponse", "QUANTITIES", "COMPONENTS", "DELAY_TAPER",
           "NEAR_CUTOFF_KZ", "MAX_ROOTS"]

#: What the sensor reads: particle velocity (m/s) or axial strain (what a surface gauge reads).
QUANTITIES = ("velocity", "strain")
#: The velocity component read.
COMPONENTS = ("axial", "radial", "tangential")
#: A root with |k| z below this is near its cutoff: there the mode's evanescent sibling
#: just below the cutoff still reaches the sensor (exp(-|k| z) > 1e-6), which a sum of
#: propagating modes leaves out; such lines' share is reported (``near_cutoff_energy``).
NEAR_CUTOFF_KZ = math.log(1e6)
#: The most (line, mode) roots a call may weight before it is refused: a load whose
#: spectrum reaches far up (a record cut off mid-pulse, say) would otherwise send the
#: tracer through tens of thousands of lines and hundreds of modes.
MAX_ROOTS = 200_000
#: Lines whose group delay z / |c_g| lies between max_delay and (1 + DELAY_TAPER)
#: max_delay are faded out with a cosine, those beyond it left out: a hard cut would ring.
DELAY_TAPER = 0.25

_FAMILY_COMPONENTS = {"longitudinal": ("axial", "radial"), "torsional": ("tangential",),
                      "flexural": ("axial", "radial", "tangential")}


@dataclass(frozen=True, eq=False)
class MultiModeResponse:
    """A sensor's signal summed over the propagating modes, and each mode's part.

    Attributes
    ----------
    times : ndarray (n,)
        s, the load's time base.
    total : ndarray (n,)
        The signal: m/s for ``quantity="velocity"``, dimensionless for ``"strain"``.
    modes : dict
        Mode label -> that mode's part of ``total`` (same unit); every mode carried by
        some line of the load's band, in order.
    quantity, component : str
    distance, radius, angle : float
        Sensor position: m from the loaded section, m from the axis, rad from the
        lateral load's direction (flexural).
    family : str
    order : int
    end : bool
        True: the load is on the end of a semi-infinite rod (twice the section response).
    dropped_energy : float
        Share of the load's spectral energy above the highest line computed.
    late_energy : dict
        Mode label -> share of that mode's spectral energy at the sensor left out
        because its group delay exceeds ``max_delay``.
    precursor_energy : float
        Share of the signal's energy before the first possible arrival z / c_p: zero for
        an exact causal response (a check of what was left out, and of wrap-around).
    max_delay : float
        s.
    near_cutoff_energy : float
        Share of the signal's spectral energy at lines where a mode is within
        |k| z < :data:`NEAR_CUTOFF_KZ` of its cutoff: there the sum of propagating modes
        misses the evanescent near field, so that part is approximate.
    ok : bool
        False when ``near_cutoff_energy`` exceeds the call's ``max_near_cutoff_energy``.
    reason : str
        Why not ok ("" if ok).
    """

    times: np.ndarray
    total: np.ndarray
    modes: dict
    quantity: str
    component: str
    distance: float
    radius: float
    angle: float
    family: str
    order: int
    end: bool
    dropped_energy: float
    late_energy: dict = field(default_factory=dict)
    precursor_energy: float = 0.0
    max_delay: float = math.nan
    near_cutoff_energy: float = 0.0
    ok: bool = True
    reason: str = ""

    @property
    def unit(self) -> str:
        """The signals' unit: "m/s" or "strain"."""
        return "m/s" if self.quantity == "velocity" else "strain"

    def to_dict(self) -> dict:
        """Plain-Python form (JSON-ready): the sensor, the flags and every signal."""
        return dict(quantity=self.quantity, component=self.component, unit=self.unit,
                    distance_m=self.distance, radius_m=self.radius, angle_rad=self.angle,
                    family=self.family, order=self.order, end=self.end, ok=self.ok,
                    reason=self.reason, dropped_energy=self.dropped_energy,
                    late_energy={k: float(v) for k, v in self.late_energy.items()},
                    precursor_energy=self.precursor_energy, max_delay_s=self.max_delay,
                    near_cutoff_energy=self.near_cutoff_energy, times_s=self.times.tolist(),
                    total=self.total.tolist(), modes={k: v.tolist() for k, v in self.modes.items()})

    def to_record(self):
        """A :class:`signals.Record` with the total and each mode as channels (named
        ``total_<unit>`` and e.g. ``L(0_2)_<unit>``: CSV names hold no commas)."""
        from ._io import Record

        u = "velocity_m_s" if self.quantity == "velocity" else "strain"
        names = [f"total_{u}"] + [f"{lab.replace(',', '_')}_{u}" for lab in self.modes]
        return Record(self.times, np.vstack([self.total, *self.modes.values()]), tuple(names))

    def to_csv(self, path):
        """Write :meth:`to_record` as CSV (see :mod:`signals._io` for the layout)."""
        return self.to_record().to_csv(path)

    def plot(self, ax=None):
        """The sum (top) and each mode's part (bottom) against time (ms).

        ``ax``: two matplotlib Axes, or None for a new figure. Returns the Axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        top, bottom = ax
        t = self.times * 1e3
        what = f"{self.component} velocity (m/s)" if self.quantity == "velocity" else "axial strain"
        top.plot(t, self.total, color="k", lw=0.8)
        top.set_ylabel(what)
        top.set_title(f"{'end' if self.end else 'section'} load, sensor at z = {self.distance:g} m, "
                      f"r = {self.radius * 1e3:.3g} mm: sum of the modes"
                      + ("" if self.ok else " (approximate near a cutoff)"))
        for lab, y in self.modes.items():
            bottom.plot(t, y, lw=0.8, label=lab)
        bottom.set_xlabel("time (ms)")
        bottom.set_ylabel(what)
        bottom.set_title("each mode's part", fontsize=10)
        bottom.legend(fontsize=8)
        for a in ax:
            a.grid(alpha=0.3)
        return ax


def multimode_response(load_history, *, dt: float, rod, distance: float,
                       family: str = "longitudinal", order: int = 0, load="uniform",
                       quantity: str = "velocity", component: str | None = None,
                       radius: float | None = None, angle: float = 0.0, end: bool = True,
                       max_delay: float | None = None,
                       max_dropped_energy: float = MAX_DROPPED_ENERGY,
                       max_lost_energy: float = MAX_LOST_ENERGY,
                       max_near_cutoff_energy: float = MAX_LOST_ENERGY,
                       progress: bool | None = False) -> MultiModeResponse:
    """The signal at ``distance`` from a loaded end, summed over every propagating mode.

    Parameters
    ----------
    load_history : array_like (n,)
        The load at t = 0, dt, ...: force, N (longitudinal: axial; flexural: lateral,
        along theta = 0) or torque, N m (torsional). It should start at rest.
    dt : float
        Sampling interval, s.
    rod : pochhammer.Rod or pochhammer.Pipe
        A solid rod or a pipe (every family).
    distance : float
        z, m, from the loaded section to the sensor (> 0). Only propagating modes are
        summed: the result is the signal where the evanescent ones have died out (a few
        radii from the load, more near a cutoff).
    family, order : str, int
        "longitudinal" (order 0), "torsional" (order 0) or "flexural" (order 1: a net
        lateral force excites only m = 1).
    load : str or callable
        How the load is spread over the section. Longitudinal: "uniform" (default),
        "axis" (a point force on the axis), "rim" (a ring at the surface); torsional:
        "uniform" (the linear Saint-Venant shear) or "rim"; flexural: "uniform". A
        callable q(r) (r in rod radii, array) gives any axisymmetric weight, normalised
        here to unit force (torque).
    quantity : {"velocity", "strain"}
        Particle velocity, m/s, or the axial strain.
    component : {"axial", "radial", "tangential"}, optional
        The velocity component (default: axial; tangential for the torsional family).
    radius : float, optional
        The sensor's distance from the axis, m (default: the outer surface, where gauges
        sit).
    angle : float
        rad from the lateral load's direction (flexural only; the fields go as cos or
        sin of it).
    end : bool
        True (default): the load acts on the end of a semi-infinite rod, taken as twice
        the response of the infinite rod loaded on a section. That is exact for a torque
        and in the bar (low-frequency) limit; at higher frequency it is the end held
        against radial (longitudinal) or axial (flexural) motion, where a free end also
        couples to evanescent end modes (Zemanek 1972). False: a section of an infinite
        rod, half the energy running each way.
    max_delay : float, optional
        Lines whose group delay z / |c_g| exceeds this (s) are left out (faded over
        :data:`DELAY_TAPER`), their share given in ``late_energy``; default twice the
        record. Must be at least the record's duration.
    max_dropped_energy : float
        Lines above the one where the load's spectrum has this share of its energy left
        are not computed (:data:`signals.MAX_DROPPED_ENERGY`).
    max_lost_energy : float
        The call is refused if more than this share of the signal's energy comes before
        the first possible arrival z / c_p (non-causal: something left out mattered;
        near a cutoff or a zero-group-velocity point the mode rings for longer than any
        FFT window holds, and that shows here).
    max_near_cutoff_energy : float
        The result is flagged (``ok=False``) when more than this share of its spectral
        energy lies at lines near a cutoff (see ``near_cutoff_energy``).
    progress : bool or None
        A bar on stderr while the modes are weighted line by line (True; None: when
        stderr is a terminal).

    Returns
    -------
    MultiModeResponse

    Notes
    -----
    Normal-mode theory of the lossless rod (B. A. Auld, Acoustic Fields and Waves in
    Solids, 1990, ch. 10): each propagating mode's amplitude is the load's work on the
    mode over four times the mode's power, both from the mode shape at the traced root.
    The static line (f = 0) takes the bar limit (L(0,1): v = F / (2 rho c0 A); T(0,1):
    v_theta = r M / (2 rho c_s J)); F(1,1) has c_g = 0 there and is left out.
    """
    x = as_float_array("load_history", load_history)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"load_history must be one-dimensional with at least 2 samples; got shape {x.shape}")
    dt = require_positive("dt", dt)
    z = require_positive("distance", distance)
    # the rod, family, order, load and sensor point as the excitation checks them, up front
    pochhammer.excitation(rod, [], family=family, order=order, load=load, radius=radius, angle=angle,
                          end=end)
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity={quantity!r} must be one of {', '.join(map(repr, QUANTITIES))}")
    if component is None:
        component = "tangential" if family == "torsional" else "axial"
    if component not in COMPONENTS:
        raise ValueError(f"component={component!r} must be one of {', '.join(map(repr, COMPONENTS))}")
    if component not in _FAMILY_COMPONENTS[family]:
        raise ValueError(f"component={component!r}: the {family} family has no {component} motion "
                         f"here (it has {', '.join(_FAMILY_COMPONENTS[family])})")
    if quantity == "strain" and (component != "axial" or family == "torsional"):
        raise ValueError("quantity='strain' is the axial strain: component must be 'axial', and the "
                         "torsional family has none")
    r0 = rod.radius if radius is None else float(radius)
    angle = float(angle)
    n = x.size
    record = n * dt
    tau_max = 2 * record if max_delay is None else require_positive("max_delay", max_delay)
    if tau_max < record:
        raise ValueError(f"max_delay={max_delay!r} s is shorter than the record ({record!r} s): "
                         "lines that arrive inside it would be left out")
    max_dropped_energy = require_positive("max_dropped_energy", max_dropped_energy)
    max_lost_energy = require_positive("max_lost_energy", max_lost_energy)
    max_near_cutoff_energy = require_positive("max_near_cutoff_energy", max_near_cutoff_energy)

    m = fast_fft_length(n + int(math.ceil((1 + DELAY_TAPER) * tau_max / dt)) + 1)
    X = sfft.rfft(x, m)
    f = sfft.rfftfreq(m, dt)
    energy = _one_sided_energy(X, m)
    total_energy = float(energy.sum())
    if total_energy == 0:
        zero = np.zeros(n)
        return MultiModeResponse(np.arange(n) * dt, zero, {}, quantity, component, z, r0, angle,
                                 family, order, bool(end), 0.0, {}, 0.0, tau_max)
    # the highest line: above it the load's spectrum holds at most max_dropped_energy
    tail = np.cumsum(energy[::-1])[::-1] / total_energy  # tail[j]: share at lines >= j
    j_hi = int(np.flatnonzero(tail > max_dropped_energy)[-1])
    dropped = float(tail[j_hi + 1]) if j_hi + 1 < f.size else 0.0
    # the modes below f_hi: about Omega (1 + c_s/c_p) / (pi (1 - eta)) per family (the
    # through-thickness resonances), an upper estimate of the roots per line
    eta = getattr(rod, "radius_ratio", 0.0)
    omega_hi = 2 * math.pi * f[j_hi] * rod.radius / rod.c_s
    roots = j_hi * (2 + 2 * omega_hi / (math.pi * (1 - eta)))
    if roots > MAX_ROOTS:
        raise ValueError(f"the load's spectrum holds energy up to {f[j_hi]:.4g} Hz (all but "
                         f"max_dropped_energy={max_dropped_energy:g} of it): about {roots:.3g} "
                         f"(line, mode) roots to weight, more than MAX_ROOTS = {MAX_ROOTS}; low-pass "
                         "the load, let it start and end at rest inside the record, or raise "
                         "max_dropped_energy")
    factor = 2.0 if end else 1.0
    Y: dict = {}
    sensor_energy: dict = {}
    late: dict = {}

    near = np.zeros(f.size, dtype=bool)

    def add(label, j, h, weight, kz=math.inf):
        if label not in Y:
            Y[label] = np.zeros(f.size, dtype=complex)
            sensor_energy[label] = 0.0
            late[label] = 0.0
        e = abs(h * X[j]) ** 2
        sensor_energy[label] += e
        late[label] += e * (1.0 - weight * weight)
        Y[label][j] += weight * h * X[j]
        if kz < NEAR_CUTOFF_KZ:
            near[j] = True

    static = _static_line(rod, family, quantity, component, r0)
    if static is not None:
        label, h, c = static
        add(label, 0, factor * h, _delay_weight(z / c, tau_max))
    if j_hi >= 1:
        _modal_lines(rod, f[1:j_hi + 1], family, order, load, r0, angle, quantity, component, z,
                     tau_max, end, lambda lab, i, h, wgt, kz: add(lab, i + 1, h, wgt, kz), progress)
    parts = {lab: sfft.irfft(Y[lab], m) for lab in sorted(Y, key=_label_key)}
    full = sum(parts.values()) if parts else np.zeros(m)
    e_all = float(np.sum(full * full))
    first = int(math.floor(z / rod.c_p / dt))
    precursor = float(np.sum(full[:first] ** 2)) / e_all if e_all > 0 else 0.0
    if precursor > max_lost_energy:
        raise ValueError(f"{precursor:.3g} of the signal's energy comes before the first possible "
                         f"arrival z/c_p = {z / rod.c_p:.4g} s, more than max_lost_energy="
                         f"{max_lost_energy:g}: what was left out matters (late lines: "
                         f"{_late_text(late, sensor_energy)}): raise max_delay, or lower max_dropped_energy, "
                         "or keep the band away from cutoffs")
    Ysum = sum(Y.values()) if Y else np.zeros(f.size, dtype=complex)
    e_lines = _one_sided_energy(Ysum, m)
    near_share = float(e_lines[near].sum() / e_lines.sum()) if e_lines.sum() > 0 else 0.0
    ok = near_share <= max_near_cutoff_energy
    reason = "" if ok else (f"{near_share:.3g} of the signal's spectral energy lies at lines within |k| z < "
                            f"{NEAR_CUTOFF_KZ:.3g} of a cutoff, where the evanescent near field (left "
                            "out) still reaches the sensor: that part is approximate")
    labels = {lab: y[:n] for lab, y in parts.items()}
    late_share = {lab: (late[lab] / sensor_energy[lab] if sensor_energy[lab] > 0 else 0.0)
                  for lab in labels}
    return MultiModeResponse(np.arange(n) * dt, full[:n], labels, quantity, component, z, r0, angle,
                             family, order, bool(end), dropped, late_share, precursor, tau_max,
                             near_share, ok, reason)


def _label_key(label: str):
    return int(label.rsplit(",", 1)[1].rstrip(")"))


def _late_text(late, energy):
    parts = [f"{lab} {late[lab] / energy[lab]:.2g}" for lab in late if energy[lab] > 0 and late[lab] > 0]
    return ", ".join(parts) or "none"


def _delay_weight(tau: float, tau_max: float) -> float:
    """1 up to tau_max, a cosine fade to 0 at (1 + DELAY_TAPER) tau_max, 0 beyond."""
    if not tau <= tau_max:
        if not tau < (1 + DELAY_TAPER) * tau_max:  # also tau = inf or NaN (c_g = 0)
            return 0.0
        s = (tau - tau_max) / (DELAY_TAPER * tau_max)
        return 0.5 * (1 + math.cos(math.pi * s))
    return 1.0


def _static_line(rod, family, quantity, component, r0):
    """(label, transfer, group velocity) at f = 0, the bar limit; None where nothing moves
    (F(1,1) starts with c_g = 0)."""
    if family == "longitudinal":
        A = math.pi * (rod.radius ** 2 - getattr(rod, "inner_radius", 0.0) ** 2)  # a pipe's wall
        if quantity == "strain":
            return "L(0,1)", -1.0 / (2 * rod.youngs_modulus * A), rod.c_bar
        return "L(0,1)", (1.0 / (2 * rod.density * rod.c_bar * A) if component == "axial" else 0.0), rod.c_bar
    if family == "torsional":
        J = 0.5 * math.pi * (rod.radius ** 4 - getattr(rod, "inner_radius", 0.0) ** 4)  # a pipe's too
        return "T(0,1)", r0 / (2 * rod.density * rod.c_s * J), rod.c_s
    return None


def _modal_lines(rod, freqs, family, order, load, radius, angle, quantity, component, z,
                 tau_max, end, add, progress=False):
    """Every propagating root at each line (:func:`pochhammer.excitation`): its transfer
    in numpy's exp(+i omega t) convention, per unit load, passed to
    ``add(label, line, h, w, kz)`` with w its delay weight and kz = |k| z."""
    ex = pochhammer.excitation(rod, freqs, family=family, order=order, load=load, radius=radius,
                               angle=angle, end=end, progress=progress)
    col = {"radial": 0, "tangential": 1, "axial": 2}[component]
    idx = np.searchsorted(freqs, ex.frequency)
    for i, j in enumerate(idx):
        kappa, cg = float(ex.wavenumber[i]), float(ex.group_velocity[i])
        om = 2 * math.pi * float(ex.frequency[i])
        u = ex.displacement[i, col]
        # computed even where the weight is 0, so that late_energy tells what was left out
        wgt = _delay_weight(z / cg if cg > 0 else math.inf, tau_max)
        h = (1j * kappa if quantity == "strain" else -1j * om) * u * np.exp(1j * kappa * z)
        # the first mode starts at f = 0 with no cutoff (and no evanescent sibling) there
        kz = math.inf if ex.mode[i] == 1 else abs(kappa) * z
        add(ex.label[i], int(j), np.conj(h), wgt, kz)
