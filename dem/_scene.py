"""A DEM scene: particles on a straight row, the interaction rule, the contact law, the
effects, excitations and sensors. Built from frozen values and checked when built."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from pochhammer.checks import as_float_array, require_positive

from ._effects import EFFECT_TYPES, Friction, Gravity, OverlapRemoval, ShearSpring, StrengthLimits
from ._history import checked_history, sample_history

__all__ = ["Particles", "NearestNeighbours", "InteractionRange", "GeometricContact",
           "NormalSpring", "ForceHistory", "Sensor", "Scene", "QUANTITIES", "DIRECTIONS"]

QUANTITIES = ("displacement", "velocity", "acceleration", "contact_force")
DIRECTIONS = ("axial", "lateral")


def _pairs_within(x, reach, keep) -> np.ndarray:
    """Pairs i < j with keep(i, j) (arrays of indices -> bools), among the candidates
    x[j] - x[i] <= reach[i] (a bound of keep's own rule), in the order (i, then j)
    ascending. x is increasing, so each particle's candidates are a slice found by
    bisection: memory and time linear in the pairs, not in N^2."""
    # widened by a hair so that rounding in x + reach never drops a pair keep() takes
    ends = np.searchsorted(x, x + reach * (1 + 1e-9) + 1e-300, side="right")
    counts = ends - np.arange(x.size) - 1
    i = np.repeat(np.arange(x.size), counts)
    starts = np.cumsum(counts) - counts  # each particle's first slot
    j = np.arange(i.size) - np.repeat(starts, counts) + i + 1
    sel = keep(i, j)
    return np.stack([i[sel], j[sel]], axis=1).astype(np.intp)


@dataclass(frozen=True, eq=False)
class Particles:
    """Spheres with centres on the rod axis.

    Parameters
    ----------
    positions : array_like, shape (N,)
        Axial centre positions, m, strictly increasing.
    radii, masses : array_like, shape (N,)
        m and kg, all > 0.
    """

    positions: np.ndarray
    radii: np.ndarray
    masses: np.ndarray

    def __post_init__(self):
        x = as_float_array("positions", self.positions)
        r = as_float_array("radii", self.radii, minimum=0.0, allow_equal=False)
        m = as_float_array("masses", self.masses, minimum=0.0, allow_equal=False)
        if not (x.size == r.size == m.size):
            raise ValueError(f"positions, radii and masses must have one length; got "
                             f"{x.size}, {r.size}, {m.size}")
        if x.size < 2:
            raise ValueError(f"positions holds {x.size} particle(s); a chain needs at least 2")
        if np.any(np.diff(x) <= 0):
            raise ValueError("positions must be strictly increasing along the axis")
        for name, a in (("positions", x), ("radii", r), ("masses", m)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @property
    def count(self) -> int:
        return int(self.positions.size)


@dataclass(frozen=True)
class NearestNeighbours:
    """Only neighbours along the row interact; requires d <= L_int < 2d for every
    neighbour spacing d (Eq. 13), so that exactly the neighbours are within range."""

    interaction_range: float

    def __post_init__(self):
        object.__setattr__(self, "interaction_range",
                           require_positive("interaction_range", self.interaction_range))


@dataclass(frozen=True)
class InteractionRange:
    """Every pair whose centre distance is <= L_int interacts (an explicit wider range)."""

    interaction_range: float

    def __post_init__(self):
        object.__setattr__(self, "interaction_range",
                           require_positive("interaction_range", self.interaction_range))


@dataclass(frozen=True)
class GeometricContact:
    """Pairs whose spheres touch or overlap (R_A + R_B >= distance) interact."""


@dataclass(frozen=True)
class NormalSpring:
    """Linear normal contact (Eq. 8, 12): give ``stiffness`` K_n (N/m) or ``modulus`` E_c
    (Pa) with K_n = E_c 2 R_A R_B / (R_A + R_B); exactly one of them."""

    stiffness: float | None = None
    modulus: float | None = None

    def __post_init__(self):
        if (self.stiffness is None) == (self.modulus is None):
            raise ValueError("NormalSpring needs exactly one of stiffness (N/m) or modulus (Pa)")
        if self.stiffness is not None:
            object.__setattr__(self, "stiffness", require_positive("stiffness", self.stiffness))
        else:
            object.__setattr__(self, "modulus", require_positive("modulus", self.modulus))

    def contact_stiffness(self, ra, rb):
        """K_n of contacts between spheres of radii ra, rb (arrays), N/m."""
        if self.stiffness is not None:
            return np.full(np.shape(ra), self.stiffness, dtype=float)
        return self.modulus * 2.0 * ra * rb / (ra + rb)


@dataclass(frozen=True, eq=False)
class ForceHistory:
    """A force on one particle: samples ``forces`` (N) at ``times`` (s, increasing from 0),
    linearly interpolated at the integration steps and zero after the last sample."""

    particle: int
    times: np.ndarray
    forces: np.ndarray
    direction: str = "axial"

    def __post_init__(self):
        t, f = checked_history(self.times, self.forces, values_name="forces")
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction={self.direction!r} must be one of {DIRECTIONS}")
        if not isinstance(self.particle, (int, np.integer)) or isinstance(self.particle, bool):
            raise ValueError(f"particle={self.particle!r} must be an integer index")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "forces", f)

    def sampled(self, dt: float, steps: int) -> np.ndarray:
        """The force at t_n = n dt, n = 0..steps (N)."""
        return sample_history(self.times, self.forces, dt, steps)


@dataclass(frozen=True)
class Sensor:
    """Record ``quantity`` of one particle: displacement (m), velocity (m/s),
    acceleration (m/s^2) along ``direction``, or contact_force (N): the sum of the contact
    forces on the particle along it."""

    particle: int
    quantity: str = "velocity"
    direction: str = "axial"

    def __post_init__(self):
        if self.quantity not in QUANTITIES:
            raise ValueError(f"quantity={self.quantity!r} must be one of {QUANTITIES}")
        if self.direction not in DIRECTIONS:
            raise ValueError(f"direction={self.direction!r} must be one of {DIRECTIONS}")
        if not isinstance(self.particle, (int, np.integer)) or isinstance(self.particle, bool):
            raise ValueError(f"particle={self.particle!r} must be an integer index")


@dataclass(frozen=True, eq=False)
class Scene:
    """What to simulate. Only the effects listed are simulated; the engine chooses the
    kernel. Contradictory or incomplete scenes are refused here, not mid-run.

    Attributes (derived)
    --------------------
    pairs : ndarray (M, 2)
        Interacting particle pairs (i < j).
    stiffness : ndarray (M,)
        K_n per contact, N/m.
    initial_overlap : ndarray (M,)
        u_int per contact, m (zero unless OverlapRemoval is listed).
    """

    particles: Particles
    interaction: object
    law: NormalSpring
    effects: tuple = ()
    excitations: tuple = ()
    sensors: tuple = ()
    pairs: np.ndarray = field(init=False, repr=False)
    stiffness: np.ndarray = field(init=False, repr=False)
    initial_overlap: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        p = self.particles
        if not isinstance(p, Particles):
            raise TypeError(f"particles={p!r} must be a dem.Particles")
        if not isinstance(self.law, NormalSpring):
            raise TypeError(f"law={self.law!r} must be a dem.NormalSpring")
        effects = tuple(self.effects)
        for e in effects:
            if not isinstance(e, EFFECT_TYPES):
                raise TypeError(f"effect {e!r} is not one of {[t.__name__ for t in EFFECT_TYPES]}")
        kinds = [type(e) for e in effects]
        dup = {k.__name__ for k in kinds if kinds.count(k) > 1 and not getattr(k, "repeatable", False)}
        if dup:
            raise ValueError(f"effects list {sorted(dup)} more than once")
        if Friction in kinds and StrengthLimits not in kinds:
            raise ValueError("Friction acts on broken contacts and needs StrengthLimits "
                             "(a bonded contact never slips)")
        if Friction in kinds and ShearSpring not in kinds:
            raise ValueError("Friction limits the shear force and needs ShearSpring")
        imposed = [i for e in effects for i in getattr(e, "imposed_particles", ())]
        for i in imposed:
            if i >= p.count:
                raise ValueError(f"a held or driven particle {i} does not exist (the scene has "
                                 f"particles 0..{p.count - 1})")
        twice = sorted({i for i in imposed if imposed.count(i) > 1})
        if twice:
            raise ValueError(f"particles {twice} are held or driven by more than one effect")
        object.__setattr__(self, "effects", effects)
        for name in ("excitations", "sensors"):
            items = tuple(getattr(self, name))
            for it in items:
                if not isinstance(it, ForceHistory if name == "excitations" else Sensor):
                    raise TypeError(f"{name} must hold dem.{'ForceHistory' if name == 'excitations' else 'Sensor'}"
                                    f" values, got {it!r}")
                if not 0 <= it.particle < p.count:
                    raise ValueError(f"{name[:-1]} particle={it.particle} does not exist "
                                     f"(the scene has particles 0..{p.count - 1})")
                if it.direction == "lateral" and ShearSpring not in kinds and Gravity not in kinds:
                    raise ValueError(f"a lateral {name[:-1]} needs lateral freedom: add ShearSpring")
            object.__setattr__(self, name, items)
        pairs = self._pairs()
        if pairs.shape[0] == 0:
            raise ValueError("no particle pair interacts under this interaction rule")
        ra, rb = p.radii[pairs[:, 0]], p.radii[pairs[:, 1]]
        dist = p.positions[pairs[:, 1]] - p.positions[pairs[:, 0]]
        overlap = ra + rb - dist
        u0 = overlap if OverlapRemoval in kinds else np.zeros_like(overlap)
        for name, a in (("pairs", pairs), ("stiffness", self.law.contact_stiffness(ra, rb)),
                        ("initial_overlap", u0)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def _pairs(self) -> np.ndarray:
        p = self.particles
        x, r = p.positions, p.radii
        rule = self.interaction
        if isinstance(rule, NearestNeighbours):
            d = np.diff(x)
            L = rule.interaction_range
            bad = np.flatnonzero(~((d <= L) & (L < 2 * d)))
            if bad.size:
                i = int(bad[0])
                raise ValueError(f"interaction_range={L!r} must satisfy d <= L_int < 2d for every "
                                 f"neighbour spacing d; spacing {d[i]!r} m between particles "
                                 f"{i} and {i + 1} does not")
            n = x.size
            return np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)
        if isinstance(rule, InteractionRange):
            L = rule.interaction_range
            return _pairs_within(x, np.full(x.size, L), lambda i, j: x[j] - x[i] <= L)
        if isinstance(rule, GeometricContact):
            return _pairs_within(x, r + r.max(), lambda i, j: x[j] - x[i] <= r[i] + r[j])
        raise TypeError(f"interaction={rule!r} must be NearestNeighbours, InteractionRange or "
                        "GeometricContact")

    def effect(self, kind):
        """The listed effect of this type, or None."""
        for e in self.effects:
            if isinstance(e, kind):
                return e
        return None

    @property
    def is_linear(self) -> bool:
        """Only linear springs and nothing that can break, slip or damp nonlinearly: the
        scene is a linear time-invariant system (one axial kernel serves it)."""
        return all(isinstance(e, OverlapRemoval) for e in self.effects)

    @property
    def is_nearest_chain(self) -> bool:
        """Contact c joins particles c and c + 1, for every c: a chain of nearest
        neighbours (tridiagonal stiffness; the fused chain kernel serves it)."""
        pi, pj = self.pairs[:, 0], self.pairs[:, 1]
        return (pi.size == self.particles.count - 1 and np.array_equal(pi, np.arange(pi.size))
                and np.array_equal(pj, pi + 1))

    @property
    def kernel_name(self) -> str:
        return "axial-linear" if self.is_linear else "planar-general"

    def describe(self) -> str:
        """Which kernel runs and why, in a few lines."""
        p = self.particles
        lines = [f"{p.count} particles, {self.pairs.shape[0]} contacts "
                 f"({type(self.interaction).__name__}), K_n {self.stiffness.min():.4g}"
                 f"..{self.stiffness.max():.4g} N/m",
                 "effects: " + (", ".join(type(e).__name__ for e in self.effects) or "none")]
        if self.is_linear:
            lines.append("kernel: axial-linear (1-D linear normal springs, velocity Verlet): "
                         "nothing in the scene needs lateral or rotational freedom, breakage, "
                         "slip or damping; the scene is linear time-invariant")
        else:
            extra = [type(e).__name__ for e in self.effects if not isinstance(e, OverlapRemoval)]
            lines.append(f"kernel: planar-general (x, y, rotation; velocity Verlet) because the "
                         f"scene lists {', '.join(extra)}")
        lines.append(f"excitations: {len(self.excitations)}, sensors: {len(self.sensors)}")
        return "\n".join(lines)

    def with_(self, **changes) -> "Scene":
        """A copy with some fields replaced (re-validated)."""
        kw = dict(particles=self.particles, interaction=self.interaction, law=self.law,
                  effects=self.effects, excitations=self.excitations, sensors=self.sensors)
        kw.update(changes)
        return Scene(**kw)

