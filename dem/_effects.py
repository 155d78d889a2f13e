"""Effects a scene may name. Each is a frozen value; a scene simulates only those it lists.

An effect says in one place what it does: its fields are checked when it is built, and
its ``pack`` method writes what the planar kernel needs of it into
:class:`~dem._layout.KernelInputs` (the slot numbers are in ``dem._layout``).

References: Knak et al., Materials 15 (2022) 2738, Eqs. (7)-(12) (shear spring, contact
law, strength limits, friction, overlap removal); Cundall's local damping.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pochhammer.checks import require_finite, require_positive

from . import _layout as L
from ._history import checked_history, sample_history

__all__ = ["OverlapRemoval", "ShearSpring", "StrengthLimits", "Friction", "Damping", "Gravity",
           "Held", "PrescribedVelocity", "EFFECT_TYPES"]


def _check_index(name: str, value) -> int:
    if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 0:
        raise ValueError(f"{name}={value!r} must be a particle index (an integer >= 0)")
    return int(value)


@dataclass(frozen=True)
class OverlapRemoval:
    """Eq. (12): a contact's force is K_n (u - u_int), u_int the overlap when it was made,
    so a chain built with overlapping spheres carries no initial force. It acts when the
    scene is built (``Scene.initial_overlap``), so it has nothing to pack."""

    def pack(self, kin: L.KernelInputs) -> None:
        pass


@dataclass(frozen=True)
class ShearSpring:
    """Incremental shear spring K_s = ratio * K_n (Eq. 7), with lateral (y) and rotational
    freedom of the particles (planar motion; rotational inertia 2/5 m R^2)."""

    ratio: float

    def __post_init__(self):
        object.__setattr__(self, "ratio", require_positive("ShearSpring.ratio", self.ratio))

    def pack(self, kin: L.KernelInputs) -> None:
        kin.flags[L.FLAG_SHEAR] = True
        kin.params[L.P_SHEAR_RATIO] = self.ratio


@dataclass(frozen=True)
class StrengthLimits:
    """Eq. (9): a bonded contact breaks when its tensile normal force exceeds T R^2 or its
    shear force exceeds C R^2 (R the smaller radius). Pa (force per radius squared)."""

    cohesion: float
    tensile: float

    def __post_init__(self):
        object.__setattr__(self, "cohesion", require_positive("StrengthLimits.cohesion", self.cohesion))
        object.__setattr__(self, "tensile", require_positive("StrengthLimits.tensile", self.tensile))

    def pack(self, kin: L.KernelInputs) -> None:
        kin.flags[L.FLAG_LIMITS] = True
        kin.params[L.P_COHESION] = self.cohesion
        kin.params[L.P_TENSILE] = self.tensile


@dataclass(frozen=True)
class Friction:
    """Eqs. (10)-(11): on a broken (unbonded) contact in compression the shear force is
    limited to coefficient * F_n (Coulomb); such a contact carries no tension."""

    coefficient: float

    def __post_init__(self):
        c = require_finite("Friction.coefficient", self.coefficient)
        if c < 0:
            raise ValueError(f"Friction.coefficient={self.coefficient!r} must be >= 0")
        object.__setattr__(self, "coefficient", c)

    def pack(self, kin: L.KernelInputs) -> None:
        kin.flags[L.FLAG_FRICTION] = True
        kin.params[L.P_FRICTION] = self.coefficient


@dataclass(frozen=True)
class Damping:
    """Damping. ``mass_proportional`` alpha (1/s): force -alpha m v on every degree of
    freedom. ``local`` lambda (0 <= lambda < 1): Cundall's local damping
    F <- F - lambda |F| sign(v), for quasi-static work (the tensile test)."""

    mass_proportional: float = 0.0
    local: float = 0.0

    def __post_init__(self):
        a = require_finite("Damping.mass_proportional", self.mass_proportional)
        lam = require_finite("Damping.local", self.local)
        if a < 0:
            raise ValueError(f"Damping.mass_proportional={self.mass_proportional!r} must be >= 0")
        if not 0.0 <= lam < 1.0:
            raise ValueError(f"Damping.local={self.local!r} must satisfy 0 <= local < 1")
        if a == 0 and lam == 0:
            raise ValueError("Damping(mass_proportional=0, local=0) damps nothing; leave it out")
        object.__setattr__(self, "mass_proportional", a)
        object.__setattr__(self, "local", lam)

    def pack(self, kin: L.KernelInputs) -> None:
        kin.params[L.P_MASS_DAMPING] = self.mass_proportional
        kin.params[L.P_LOCAL_DAMPING] = self.local


@dataclass(frozen=True)
class Gravity:
    """A uniform body acceleration (m/s^2): ``axial`` along the row, ``lateral`` across it."""

    axial: float = 0.0
    lateral: float = -9.81

    def __post_init__(self):
        object.__setattr__(self, "axial", require_finite("Gravity.axial", self.axial))
        object.__setattr__(self, "lateral", require_finite("Gravity.lateral", self.lateral))

    def pack(self, kin: L.KernelInputs) -> None:
        kin.params[L.P_GRAVITY_AXIAL] = self.axial
        kin.params[L.P_GRAVITY_LATERAL] = self.lateral


@dataclass(frozen=True)
class Held:
    """Particles held in place: no axial, lateral or rotational motion (a support).

    ``particles``: the indices held. Forces on them are still recorded by a
    ``contact_force`` sensor, which then reads the support's reaction.
    """

    particles: tuple

    def __post_init__(self):
        idx = tuple(_check_index("Held.particles", i) for i in np.atleast_1d(self.particles).tolist())
        if not idx:
            raise ValueError("Held.particles must name at least one particle")
        if len(set(idx)) != len(idx):
            raise ValueError(f"Held.particles={idx!r} lists a particle more than once")
        object.__setattr__(self, "particles", idx)

    @property
    def imposed_particles(self) -> tuple:
        return self.particles

    def pack(self, kin: L.KernelInputs) -> None:
        for i in self.particles:
            kin.imposed[i] = 1


@dataclass(frozen=True, eq=False)
class PrescribedVelocity:
    """One particle driven at an axial velocity history (m/s), its lateral and rotational
    motion held: samples ``velocities`` at ``times`` (s, increasing from 0), linear between
    samples (exact at them), zero after the last. A scene may list several, one per
    particle."""

    particle: int
    times: np.ndarray
    velocities: np.ndarray

    repeatable = True  # a scene may drive several particles

    def __post_init__(self):
        object.__setattr__(self, "particle", _check_index("PrescribedVelocity.particle", self.particle))
        t, v = checked_history(self.times, self.velocities, values_name="velocities")
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "velocities", v)

    @property
    def imposed_particles(self) -> tuple:
        return (self.particle,)

    def pack(self, kin: L.KernelInputs) -> None:
        kin.imposed[self.particle] = 1
        kin.driven.append(self.particle)
        kin.driven_velocity.append(sample_history(self.times, self.velocities, kin.dt, kin.steps))


EFFECT_TYPES = (OverlapRemoval, ShearSpring, StrengthLimits, Friction, Damping, Gravity, Held,
                PrescribedVelocity)
