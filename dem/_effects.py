"""Effects a scene may name. Each is a frozen value; a scene simulates only those it lists.

References: Knak et al., Materials 15 (2022) 2738, Eqs. (7)-(12); SPEC section 3.
"""

from __future__ import annotations

from dataclasses import dataclass

from pochhammer._validation import require_finite, require_positive

__all__ = ["OverlapRemoval", "ShearSpring", "StrengthLimits", "Friction", "Damping", "Gravity",
           "EFFECT_TYPES"]


@dataclass(frozen=True)
class OverlapRemoval:
    """Eq. (12): a contact's force is K_n (u - u_int), u_int the overlap when it was made,
    so a chain built with overlapping spheres carries no initial force."""


@dataclass(frozen=True)
class ShearSpring:
    """Incremental shear spring K_s = ratio * K_n (Eq. 7), with lateral (y) and rotational
    freedom of the particles (planar motion; rotational inertia 2/5 m R^2)."""

    ratio: float

    def __post_init__(self):
        object.__setattr__(self, "ratio", require_positive("ShearSpring.ratio", self.ratio))


@dataclass(frozen=True)
class StrengthLimits:
    """Eq. (9): a bonded contact breaks when its tensile normal force exceeds T R^2 or its
    shear force exceeds C R^2 (R the smaller radius). Pa (force per radius squared)."""

    cohesion: float
    tensile: float

    def __post_init__(self):
        object.__setattr__(self, "cohesion", require_positive("StrengthLimits.cohesion", self.cohesion))
        object.__setattr__(self, "tensile", require_positive("StrengthLimits.tensile", self.tensile))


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


@dataclass(frozen=True)
class Gravity:
    """A uniform body acceleration (m/s^2): ``axial`` along the row, ``lateral`` across it."""

    axial: float = 0.0
    lateral: float = -9.81

    def __post_init__(self):
        object.__setattr__(self, "axial", require_finite("Gravity.axial", self.axial))
        object.__setattr__(self, "lateral", require_finite("Gravity.lateral", self.lateral))


EFFECT_TYPES = (OverlapRemoval, ShearSpring, StrengthLimits, Friction, Damping, Gravity)
