"""Result objects of the tracer: they export and plot themselves."""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._rod import Rod

__all__ = ["ModeSet", "Branch", "DispersionCurves", "ZGVPoints", "CSV_COLUMNS"]

#: Column order of :meth:`DispersionCurves.to_csv` (one row per root).
CSV_COLUMNS = ("frequency_hz", "mode", "wavenumber_rad_m", "phase_velocity_m_s",
               "group_velocity_m_s")


def _json_number(v: float):
    # JSON has no infinity: the phase speed at a cutoff (k = 0) is written as null
    return float(v) if math.isfinite(v) else None


_LETTER = {"longitudinal": "L", "torsional": "T", "flexural": "F"}


def spell_label(family: str, order: int, n) -> str:
    """``"L(0,n)"``, ``"T(0,n)"`` or ``"F(m,n)"`` (``n`` a number or the letter n); the
    one place labels are spelled. :func:`pochhammer.mode_label` checks its arguments."""
    return f"{_LETTER[family]}({order},{n})"


#: A pipe's L(0,n) or F(m,n) mode shape is refused when its surface traction exceeds
#: this fraction of its largest stress (measured in double precision: 1e-16 to 1e-13;
#: F(1,1) near the origin, where its fields tend to one rigid motion, and any profile
#: whose double traction exceeds PIPE_SHAPE_MP_ABOVE are computed in mpmath,
#: :mod:`pochhammer._pipe_shapes`, to 1e-30 or better).
PIPE_SHAPE_TRACTION_TOL = 1e-8


def check_pipe_profile(label: str, frequency: float, trac: float) -> None:
    """Refuse a pipe's L(0,n)/F(m,n) profile whose surface traction residual exceeds
    PIPE_SHAPE_TRACTION_TOL (its shape, energy velocity and excitation would be wrong)."""
    if not trac <= PIPE_SHAPE_TRACTION_TOL:
        from ._tracer import TracerError

        raise TracerError(f"the profile of {label} at {frequency:.6g} Hz leaves a surface traction of "
                          f"{trac:.2g} of its largest stress (above PIPE_SHAPE_TRACTION_TOL = "
                          f"{PIPE_SHAPE_TRACTION_TOL:g}): its fields, in double precision and "
                          "then in mpmath, do not resolve it")


@dataclass(frozen=True)
class ModeSet:
    """Every propagating mode of one family at one frequency, ordered by wavenumber.

    Attributes
    ----------
    frequency : float
        Frequency f, Hz.
    wavenumber : ndarray
        Axial wavenumber k, rad/m, ascending.
    phase_velocity, group_velocity : ndarray
        m/s. The group velocity is negative on a backward-wave branch; the phase speed
        is ``inf`` exactly at a cutoff (k = 0).
    label : tuple of str
        ``"L(0,n)"``, ``"T(0,n)"`` or ``"F(m,n)"`` for each root; ``mode`` holds n.
    converged, residual : ndarray
        Per root: converged flag, and backward error |D| / (|k D_k| + |omega D_omega|).
    reason : tuple of str
        Per root: why it is not converged ("" where it is). Only ``strict=False`` returns
        such roots.
    family : str
        "longitudinal", "torsional" or "flexural".
    order : int
        Circumferential order m (0 for L and T).
    rod : Rod or None
        The rod (needed by :meth:`mode_shape` and :attr:`energy_velocity`).
    """

    frequency: float
    wavenumber: np.ndarray
    phase_velocity: np.ndarray
    group_velocity: np.ndarray
    mode: np.ndarray
    label: tuple
    converged: np.ndarray
    residual: np.ndarray
    reason: tuple = ()
    family: str = "longitudinal"
    order: int = 0
    rod: Rod | None = None

    def __len__(self) -> int:
        return int(self.wavenumber.size)

    def _root(self, i: int):
        from .checks import require_integer

        i = require_integer("i", i, minimum=0)
        if i >= len(self):
            raise IndexError(f"i={i} is out of range: this ModeSet holds {len(self)} roots")
        if self.rod is None:
            raise ValueError("this ModeSet has no rod; make it with pochhammer.modes_at")
        rod = self.rod
        return i, rod, self.wavenumber[i] * rod.radius, 2 * math.pi * self.frequency * rod.radius / rod.c_s

    def mode_shape(self, i: int, r=None):
        """Displacements and stresses of root ``i`` over the radius: a
        :class:`pochhammer.ModeShape`.

        ``r``: radii, m, in [0, a] (default 201 points from the axis to the surface);
        for a pipe in [inner, outer] radius (default 201 points across the wall).
        The profile is built from the null vector of the traction matrix at the root
        (see :mod:`pochhammer._shapes` for the fields and the normalisation; a pipe's
        L(0,n) and F(m,n): :mod:`pochhammer._pipe_shapes`, Gazis's fields on scaled Bessel
        pairs, or for a thin wall the state carried across it by the transfer matrix, in
        double precision (in mpmath for F(1,1) near the origin and wherever the double
        profile leaves a traction above PIPE_SHAPE_MP_ABOVE), refused if its surface traction exceeds
        PIPE_SHAPE_TRACTION_TOL of its largest stress); a pipe's T(0,n) in closed form,
        u_theta = Y2(beta a) J1(beta r) - J2(beta a) Y1(beta r), or r for T(0,1).
        """
        from ._shapes import ModeShape, mode_shape_dimensionless
        from .checks import as_float_array

        i, rod, x, w = self._root(i)
        a = rod.radius
        inner = getattr(rod, "inner_radius", 0.0)
        rr = np.linspace(inner, a, 201) if r is None else as_float_array("r", r, minimum=0.0)
        if np.any(rr > a * (1 + 1e-12)) or np.any(rr < inner * (1 - 1e-12)):
            bad = float(rr[(rr > a * (1 + 1e-12)) | (rr < inner * (1 - 1e-12))][0])
            where = (f"the pipe's wall ({inner!r} to {a!r} m)" if inner > 0
                     else f"the rod (radius {a!r} m)")
            raise ValueError(f"r holds {bad!r} m, outside {where}")
        if inner > 0 and self.family != "torsional":
            from ._pipe_shapes import pipe_mode_shape_dimensionless

            (U, V, W), st, trac = pipe_mode_shape_dimensionless(
                self.order, x, w, rod.speed_ratio_squared, rod.radius_ratio, rr / a)
            check_pipe_profile(self.label[i], self.frequency, trac)
        elif inner > 0:  # a pipe's T(0,n): u_theta only, in closed form
            from ._pipe import torsional_shape_dimensionless

            eta = rod.radius_ratio
            V, s_rt, s_tz = torsional_shape_dimensionless(x, w, eta, np.concatenate([rr / a, [eta, 1.0]]))
            smax = max(np.max(np.abs(s_rt)), np.max(np.abs(s_tz)), 1e-300)
            trac = float(max(abs(s_rt[-2]), abs(s_rt[-1])) / smax)
            z = np.zeros(rr.size)
            U, V, W = z, V[:-2], z
            st = {"rr": z, "rt": s_rt[:-2], "rz": z, "tt": z, "zz": z, "tz": s_tz[:-2]}
        else:
            (U, V, W), st, trac = mode_shape_dimensionless(self.family, self.order, x, w,
                                                           rod.speed_ratio_squared, rr / a)
        mu = rod.shear_modulus / a  # stress per metre of displacement
        return ModeShape(rr, U, V, W, mu * st["rr"], mu * st["rt"], mu * st["rz"], mu * st["tt"],
                         mu * st["zz"], mu * st["tz"], self.label[i], self.frequency,
                         float(self.wavenumber[i]), float(trac))

    @property
    def energy_velocity(self) -> np.ndarray:
        """Energy velocity c_e (m/s) of every root: axial power flux over stored energy,
        by quadrature of the mode shape. For these lossless modes it equals the group
        velocity (a check of shapes, stresses and slopes alike); at a cutoff (k = 0) the
        flux and c_e vanish."""
        from ._shapes import energy_velocity_dimensionless

        out = np.empty(len(self))
        for i in range(len(self)):
            _, rod, x, w = self._root(i)
            if w == 0.0:  # omega = 0: the limit along the branch, as for group_velocity
                out[i] = self.group_velocity[i]
                continue
            if hasattr(rod, "inner_radius") and self.family != "torsional":
                from ._pipe_shapes import pipe_energy_velocity_dimensionless

                ce, _, trac = pipe_energy_velocity_dimensionless(self.order, x, w, rod.speed_ratio_squared,
                                                                 rod.radius_ratio)
                check_pipe_profile(self.label[i], self.frequency, trac)
            elif hasattr(rod, "inner_radius"):
                from ._pipe import torsional_energy_velocity_dimensionless

                ce, _ = torsional_energy_velocity_dimensionless(x, w, rod.radius_ratio)
            else:
                ce, _ = energy_velocity_dimensionless(self.family, self.order, x, w,
                                                      rod.speed_ratio_squared)
            out[i] = ce * rod.c_s
        return out


@dataclass(frozen=True)
class Branch:
    """One traced branch (L(0,n), T(0,n) or F(m,n)), its roots ordered by wavenumber (SI units).

    Ordered by k, the points follow the curve through a zero-group-velocity point,
    where frequency turns back. ``converged``, ``residual`` and ``reason`` per root, and
    ``family`` and ``order``, as in :class:`ModeSet`.
    """

    mode: int
    cutoff_hz: float
    frequency: np.ndarray
    wavenumber: np.ndarray
    phase_velocity: np.ndarray
    group_velocity: np.ndarray
    converged: np.ndarray
    residual: np.ndarray
    reason: tuple = ()
    family: str = "longitudinal"
    order: int = 0

    @property
    def label(self) -> str:
        return spell_label(self.family, self.order, self.mode)


@dataclass(frozen=True)
class DispersionCurves:
    """Dispersion curves of one mode family of a rod.

    Attributes
    ----------
    rod : Rod
    frequencies : ndarray
        The frequencies asked for, Hz.
    branches : tuple of Branch
        e.g. L(0,1), L(0,2), ... (only branches with at least one root).
    family : str
        "longitudinal", "torsional" or "flexural".
    order : int
        Circumferential order m (0 for L and T).
    wavenumbers : ndarray or None
        The wavenumbers asked for, rad/m, when made by :func:`pochhammer.frequencies_at`
        (then ``frequencies`` holds the frequencies found); None otherwise.
    """

    rod: Rod
    frequencies: np.ndarray
    branches: tuple = field(default_factory=tuple)
    family: str = "longitudinal"
    order: int = 0
    wavenumbers: np.ndarray | None = None

    @property
    def family_label(self) -> str:
        """``"L(0,n)"``, ``"T(0,n)"`` or ``"F(m,n)"`` with m filled in."""
        return spell_label(self.family, self.order, "n")

    def branch(self, mode: int) -> Branch:
        """The branch of number n = ``mode``; raises KeyError if it has no root here."""
        for b in self.branches:
            if b.mode == mode:
                return b
        raise KeyError(f"mode={mode!r}: {spell_label(self.family, self.order, mode)} has no root "
                       "at these frequencies "
                       f"(modes present: {[b.mode for b in self.branches]})")

    def rows(self):
        """One tuple per root in :data:`CSV_COLUMNS` order, by frequency then wavenumber."""
        out = []
        for b in self.branches:
            for i in range(b.wavenumber.size):
                out.append((float(b.frequency[i]), b.label, float(b.wavenumber[i]),
                            float(b.phase_velocity[i]), float(b.group_velocity[i])))
        out.sort(key=lambda row: (row[0], row[2]))
        return out

    def to_csv(self, path) -> Path:
        """Write one row per root with columns :data:`CSV_COLUMNS`; returns the path."""
        path = Path(path)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(CSV_COLUMNS)
            for row in self.rows():
                w.writerow([repr(v) if isinstance(v, float) else v for v in row])
        return path

    def to_dict(self) -> dict:
        """Plain-Python form (JSON-ready); infinite phase speeds become None. A pipe is
        written under "pipe" with both radii, a rod under "rod"."""
        rod = self.rod
        material = {"density_kg_m3": rod.density, "youngs_modulus_pa": rod.youngs_modulus,
                    "poisson_ratio": rod.poisson_ratio, "c_p_m_s": rod.c_p, "c_s_m_s": rod.c_s,
                    "c_bar_m_s": rod.c_bar, "c_rayleigh_m_s": rod.c_rayleigh}
        if hasattr(rod, "inner_radius"):
            geometry = {"pipe": {"inner_radius_m": rod.inner_radius,
                                 "outer_radius_m": rod.outer_radius, **material}}
        else:
            geometry = {"rod": {"radius_m": rod.radius, **material}}
        return {
            **geometry,
            "family": self.family,
            "order": self.order,
            **({} if self.wavenumbers is None
               else {"wavenumbers_rad_m": [float(k) for k in self.wavenumbers]}),
            "frequencies_hz": [float(f) for f in self.frequencies],
            "branches": [{
                "mode": b.label,
                "cutoff_hz": b.cutoff_hz,
                "frequency_hz": b.frequency.tolist(),
                "wavenumber_rad_m": b.wavenumber.tolist(),
                "phase_velocity_m_s": [_json_number(v) for v in b.phase_velocity],
                "group_velocity_m_s": b.group_velocity.tolist(),
            } for b in self.branches],
        }

    def to_json(self, path) -> Path:
        """Write :meth:`to_dict` as JSON; returns the path."""
        path = Path(path)
        path.write_text(json.dumps(self.to_dict(), indent=1))
        return path

    def plot(self, ax=None, *, quantity: str = "both", x_axis: str = "frequency",
             max_speed: float | None = None):
        """Plot phase and/or group velocity of every branch, each on its own axis.

        Each branch is drawn in the order of its wavenumber, so a backward-wave branch
        folds back through its zero-group-velocity point; its backward part (negative
        group velocity) is drawn dashed.

        Parameters
        ----------
        ax : matplotlib Axes or sequence of two Axes, optional
            Where to draw; new axes are made if omitted.
        quantity : {"both", "phase", "group"}
        x_axis : {"frequency", "dimensionless", "fd"}
            Frequency in kHz; omega b / c_s (b the outer radius); or frequency times
            thickness in MHz mm (the wall for a pipe, the diameter for a rod: the axis of
            DISPERSE and the Dispersion Calculator).
        max_speed : float, optional
            Upper limit of the phase-velocity axis, m/s (default 2.5 c_p, since phase
            speeds diverge at cutoffs).

        Returns
        -------
        list of matplotlib Line2D
        """
        import matplotlib.pyplot as plt

        if quantity not in ("both", "phase", "group"):
            raise ValueError(f"quantity={quantity!r} must be 'both', 'phase' or 'group'")
        if x_axis not in ("frequency", "dimensionless", "fd"):
            raise ValueError(f"x_axis={x_axis!r} must be 'frequency', 'dimensionless' or 'fd'")
        kinds = ["phase", "group"] if quantity == "both" else [quantity]
        if ax is None:
            _, axes = plt.subplots(len(kinds), 1, figsize=(7, 3.2 * len(kinds)), sharex=True,
                                   squeeze=False)
            axes = list(axes[:, 0])
        else:
            axes = list(np.atleast_1d(ax))
            if len(axes) != len(kinds):
                raise ValueError(f"ax holds {len(axes)} axes; quantity={quantity!r} needs {len(kinds)}")
        rod = self.rod
        if x_axis == "frequency":
            scale, xlabel = 1e-3, "frequency f (kHz)"
        elif x_axis == "dimensionless":
            scale, xlabel = 2 * np.pi * rod.radius / rod.c_s, r"$\omega b / c_s$"
        else:
            d = getattr(rod, "thickness", 2.0 * rod.radius)
            scale = 1e-6 * d * 1e3
            xlabel = ("frequency × wall thickness (MHz·mm)" if hasattr(rod, "thickness")
                      else "frequency × diameter (MHz·mm)")
        top = max_speed if max_speed is not None else 2.5 * rod.c_p
        lines = []
        for kind, a in zip(kinds, axes):
            for i, b in enumerate(self.branches):
                v = b.phase_velocity if kind == "phase" else b.group_velocity
                color = f"C{i % 10}"
                lines += a.plot(b.frequency * scale, v, lw=1.2, color=color, label=b.label)
                back = np.where(b.group_velocity < 0, v, np.nan)
                if np.isfinite(back).any():
                    lines += a.plot(b.frequency * scale, back, lw=2.4, ls="--", color=color)
            a.set_ylabel(f"{kind} velocity (m/s)")
            low = min((float(np.min(b.group_velocity)) for b in self.branches), default=0.0)
            a.set_ylim(min(0.0, 1.05 * low) if kind == "group" else 0.0,
                       top if kind == "phase" else 1.1 * max(rod.c_p, rod.c_s))
            if kind == "group" and low < 0:
                a.axhline(0.0, color="0.5", lw=0.6)
            a.grid(alpha=0.3)
        axes[-1].set_xlabel(xlabel)
        axes[0].legend(fontsize=7, ncol=4, loc="upper right")
        if any(np.any(b.group_velocity < 0) for b in self.branches):
            axes[-1].text(0.01, 0.02, "dashed: backward wave (negative group velocity)",
                          transform=axes[-1].transAxes, fontsize=7, color="0.3")
        return lines


@dataclass(frozen=True)
class ZGVPoints:
    """Zero-group-velocity points of one family, ascending in frequency (SI units).

    Attributes
    ----------
    frequency : ndarray
        Hz.
    wavenumber : ndarray
        rad/m (> 0).
    mode : ndarray
        n of each point's branch (its rank at that k); ``label`` as "F(2,1)" etc.
    family, order
        As in :class:`DispersionCurves`.
    """

    frequency: np.ndarray
    wavenumber: np.ndarray
    mode: np.ndarray
    label: tuple
    family: str = "longitudinal"
    order: int = 0

    def __len__(self) -> int:
        return int(self.frequency.size)

    def to_dict(self) -> dict:
        """Plain-Python form (JSON-ready)."""
        return {"family": self.family, "order": self.order,
                "points": [{"mode": lab, "frequency_hz": float(f), "wavenumber_rad_m": float(k)}
                           for lab, f, k in zip(self.label, self.frequency, self.wavenumber)]}
