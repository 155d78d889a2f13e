"""The rod: an isotropic, linear-elastic, solid circular cylinder (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

from .checks import require_in_open_interval, require_positive

__all__ = ["Rod", "rayleigh_speed_ratio", "speed_ratio_squared", "poisson_ratio_of",
           "IsotropicMaterial"]


def speed_ratio_squared(poisson_ratio: float) -> float:
    """r = (c_s / c_p)^2 = (1 - 2 nu) / (2 (1 - nu)), the only material number in the curves."""
    return (1.0 - 2.0 * poisson_ratio) / (2.0 * (1.0 - poisson_ratio))


def poisson_ratio_of(r: float) -> float:
    """The inverse of :func:`speed_ratio_squared`: nu = (1 - 2 r) / (2 (1 - r))."""
    return (1.0 - 2.0 * r) / (2.0 * (1.0 - r))


def rayleigh_speed_ratio(poisson_ratio: float) -> float:
    """Return c_R / c_s, the exact root of the Rayleigh equation.

    Solves ``(2 - xi^2)^2 = 4 sqrt(1 - xi^2 c_s^2/c_p^2) sqrt(1 - xi^2)`` for
    ``0 < xi < 1``. The function is divided by ``xi^2`` so that the trivial root
    ``xi = 0`` is removed and the bracket ``(0, 1]`` holds exactly one sign change.
    """
    from scipy.optimize import brentq  # loaded when first needed: import pochhammer stays light

    nu = require_in_open_interval("poisson_ratio", poisson_ratio, -1.0, 0.5)
    kinv2 = speed_ratio_squared(nu)

    def f(xi: float) -> float:
        x2 = xi * xi
        return ((2.0 - x2) ** 2 - 4.0 * math.sqrt(1.0 - x2 * kinv2) * math.sqrt(1.0 - x2)) / x2

    return brentq(f, 1e-6, 1.0, xtol=1e-16, rtol=8.9e-16, maxiter=200)


class IsotropicMaterial:
    """The derived speeds of an isotropic elastic solid; mixed into :class:`Rod` and
    :class:`pochhammer.Pipe` (which hold ``density``, ``youngs_modulus``,
    ``poisson_ratio``)."""

    density: float
    youngs_modulus: float
    poisson_ratio: float

    def _check_material(self) -> None:
        object.__setattr__(self, "density", require_positive("density", self.density))
        object.__setattr__(self, "youngs_modulus",
                           require_positive("youngs_modulus", self.youngs_modulus))
        object.__setattr__(self, "poisson_ratio",
                           require_in_open_interval("poisson_ratio", self.poisson_ratio, -1.0, 0.5))
        # every derived speed must be a positive finite double (E / rho can overflow or
        # underflow even when E and rho are fine on their own)
        for name, v in (("c_s", self.c_s), ("c_p", self.c_p), ("c_bar", self.c_bar)):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"youngs_modulus={self.youngs_modulus!r} Pa and density="
                                 f"{self.density!r} kg/m^3 give {name} = {v!r} m/s; their ratio "
                                 "must keep the wave speeds positive and finite in double precision")

    @staticmethod
    def _material_from_speeds(density: float, c_p: float, c_s: float) -> tuple:
        """(density, youngs_modulus, poisson_ratio) from the bulk speeds (m/s)."""
        c_p = require_positive("c_p", c_p)
        c_s = require_positive("c_s", c_s)
        if c_p * c_p <= 4.0 / 3.0 * c_s * c_s:
            raise ValueError(f"c_p={c_p!r} must exceed c_s*sqrt(4/3)={c_s * math.sqrt(4 / 3)!r} "
                             "(Poisson ratio > -1)")
        nu = poisson_ratio_of((c_s / c_p) ** 2)
        rho = require_positive("density", density)
        return rho, 2.0 * rho * c_s * c_s * (1.0 + nu), nu

    @property
    def shear_modulus(self) -> float:
        """Shear modulus G = E / (2 (1 + nu)), Pa."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def c_s(self) -> float:
        """Shear (transverse) bulk speed, m/s."""
        return math.sqrt(self.shear_modulus / self.density)

    @property
    def c_p(self) -> float:
        """Dilatational (longitudinal) bulk speed, m/s."""
        nu = self.poisson_ratio
        return math.sqrt(self.youngs_modulus * (1 - nu) / (self.density * (1 + nu) * (1 - 2 * nu)))

    @property
    def c_bar(self) -> float:
        """Bar speed c_0 = sqrt(E / rho), m/s: the long-wave limit of L(0,1)."""
        return math.sqrt(self.youngs_modulus / self.density)

    @cached_property
    def c_rayleigh(self) -> float:
        """Rayleigh surface-wave speed, m/s: the short-wave limit of L(0,1)."""
        return self.c_s * rayleigh_speed_ratio(self.poisson_ratio)

    @property
    def speed_ratio_squared(self) -> float:
        """(c_s / c_p)^2 = (1 - 2 nu) / (2 (1 - nu)), the only material number in the curves."""
        return speed_ratio_squared(self.poisson_ratio)


@dataclass(frozen=True)
class Rod(IsotropicMaterial):
    """A solid isotropic elastic rod.

    Parameters
    ----------
    radius : float
        Rod radius a, m (> 0).
    density : float
        Mass density rho, kg/m^3 (> 0).
    youngs_modulus : float
        Young's modulus E, Pa (> 0).
    poisson_ratio : float
        Poisson ratio nu, dimensionless: every isotropic solid, ``-1 < nu < 0.5``
        (auxetic ones included). The tracer is tested against mpmath from nu = -0.999
        to 0.499.

    Notes
    -----
    Derived speeds (m/s): ``c_p`` (dilatational), ``c_s`` (shear), ``c_bar`` (bar
    speed sqrt(E/rho)), ``c_rayleigh`` (exact root of the Rayleigh equation).

    Examples
    --------
    >>> from pochhammer import Rod
    >>> rod = Rod(radius=5.1e-3, density=7850.66, youngs_modulus=208.72e9, poisson_ratio=0.3)
    >>> round(rod.c_bar, 1)
    5156.2
    """

    radius: float
    density: float
    youngs_modulus: float
    poisson_ratio: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", require_positive("radius", self.radius))
        self._check_material()

    @classmethod
    def from_speeds(cls, *, radius: float, density: float, c_p: float, c_s: float) -> "Rod":
        """Build a rod from its bulk speeds (m/s); requires ``c_p > c_s * sqrt(4/3)``."""
        rho, youngs, nu = cls._material_from_speeds(density, c_p, c_s)
        return cls(radius=radius, density=rho, youngs_modulus=youngs, poisson_ratio=nu)

    def scaled(self, factor: float) -> "Rod":
        """The same rod with its radius multiplied by ``factor`` (scaling law tests)."""
        return Rod(self.radius * require_positive("factor", factor), self.density,
                   self.youngs_modulus, self.poisson_ratio)
