"""The pipe: a hollow isotropic elastic cylinder, and its exact torsional modes.

Torsional modes T(0,n) of a hollow cylinder, inner radius a = eta b, outer radius b
(Gazis 1959): u_theta = V(r), and the traction sigma_rtheta / mu = V' - V/r vanishes on
both surfaces. V = r (the rigid twist) satisfies it at every k: T(0,1), omega = c_s k,
exactly. The others have beta b = q_n, the positive roots of the Bessel cross product

    J2(q eta) Y2(q) - J2(q) Y2(q eta) = 0,

so that, exactly, Omega^2 = x^2 + q_n^2 (x = k b, Omega = omega b / c_s). The cross
product has no root at q -> 0 (it tends to (eta^-2 - eta^2) / (2 pi)) and its roots are
simple and about pi / (1 - eta) apart (Sturm), the plate SH limit.

References
----------
D. C. Gazis, J. Acoust. Soc. Am. 31 (1959) 568-578.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ._rod import IsotropicMaterial
from .checks import require_positive

__all__ = ["Pipe", "MAX_RADIUS_RATIO", "torsional_pipe_zeros"]

#: Largest inner/outer radius ratio accepted: thinner walls than 1 % of the radius are
#: refused rather than traced with a loss of accuracy nobody has checked.
MAX_RADIUS_RATIO = 0.99
#: The radius-ratio check allows this many units of rounding (a ratio formed as 0.99 * b /
#: b is 0.99 plus one ulp): the ratio is used as given, not clamped.
RATIO_SLACK_ULPS = 4
_EPS = 2.0 ** -52


@dataclass(frozen=True)
class Pipe(IsotropicMaterial):
    """A hollow isotropic elastic cylinder (a pipe or tube).

    Parameters
    ----------
    inner_radius : float
        Inner radius a, m (> 0, and a / b <= MAX_RADIUS_RATIO = 0.99).
    outer_radius : float
        Outer radius b, m (> a).
    density, youngs_modulus, poisson_ratio
        As for :class:`pochhammer.Rod`: every isotropic solid, ``-1 < nu < 0.5``.

    Notes
    -----
    Dimensionless quantities of a pipe use the outer radius: x = k b, omega b / c_s.
    ``radius`` is the outer radius (so code written for a rod's scale works).
    For a solid cylinder use :class:`pochhammer.Rod`.

    Examples
    --------
    >>> from pochhammer import Pipe
    >>> p = Pipe(inner_radius=0.04, outer_radius=0.05, density=7850.0, youngs_modulus=200e9,
    ...          poisson_ratio=0.3)
    >>> round(p.radius_ratio, 3), round(p.thickness * 1e3, 3)
    (0.8, 10.0)
    """

    inner_radius: float
    outer_radius: float
    density: float
    youngs_modulus: float
    poisson_ratio: float

    def __post_init__(self) -> None:
        a = require_positive("inner_radius", self.inner_radius)
        b = require_positive("outer_radius", self.outer_radius)
        if not a < b:
            raise ValueError(f"inner_radius={a!r} m must be < outer_radius={b!r} m")
        # a few ulps of slack: 0.99 * b given as the inner radius divides back to 0.99 + 1 ulp
        if not a / b <= MAX_RADIUS_RATIO * (1.0 + RATIO_SLACK_ULPS * _EPS):
            raise ValueError(f"inner_radius / outer_radius = {a / b!r} must be <= "
                             f"MAX_RADIUS_RATIO = {MAX_RADIUS_RATIO} (a wall of at least 1 % of the radius)")
        object.__setattr__(self, "inner_radius", a)
        object.__setattr__(self, "outer_radius", b)
        self._check_material()

    @classmethod
    def from_speeds(cls, *, inner_radius: float, outer_radius: float, density: float,
                    c_p: float, c_s: float) -> "Pipe":
        """Build a pipe from its bulk speeds (m/s); requires ``c_p > c_s * sqrt(4/3)``."""
        rho, youngs, nu = cls._material_from_speeds(density, c_p, c_s)
        return cls(inner_radius=inner_radius, outer_radius=outer_radius, density=rho,
                   youngs_modulus=youngs, poisson_ratio=nu)

    @property
    def radius(self) -> float:
        """The outer radius b, m (the length scale of the dimensionless variables)."""
        return self.outer_radius

    @property
    def radius_ratio(self) -> float:
        """eta = a / b."""
        return self.inner_radius / self.outer_radius

    @property
    def thickness(self) -> float:
        """Wall thickness b - a, m."""
        return self.outer_radius - self.inner_radius


def _cross(q, eta):
    from scipy import special  # loaded when first needed: import pochhammer stays light

    return special.jv(2, q * eta) * special.yv(2, q) - special.jv(2, q) * special.yv(2, q * eta)


@functools.lru_cache(maxsize=64)
def _zeros(eta: float, q_limit: float) -> np.ndarray:
    from scipy.optimize import brentq

    step = 0.05 * math.pi / (1.0 - eta)  # 20 points per root spacing
    q = np.arange(step, q_limit + 2 * step, step)
    v = _cross(q, eta)
    idx = np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)
    z = np.array([brentq(_cross, q[i], q[i + 1], args=(eta,), xtol=1e-15, rtol=8.9e-16) for i in idx])
    return z[z <= q_limit]


def torsional_pipe_zeros(eta: float, q_limit: float) -> np.ndarray:
    """The roots q_n = beta b of the torsional cross product up to ``q_limit``."""
    limit = max(float(q_limit), 1.0)
    limit = 2.0 ** math.ceil(math.log2(limit))  # cache by power of two
    z = _zeros(float(eta), limit)
    return z[z <= q_limit]


def torsional_shape_dimensionless(x: float, w: float, eta: float, r):
    """T(0,n) of the pipe at a root: V(r) and its two stresses (shear modulus 1, r in
    units of the outer radius), normalised so that max |V| over r is 1 and positive.

    V = r for T(0,1) (beta = 0, the rigid twist); otherwise the traction-free combination
    V = Y2(beta a) J1(beta r) - J2(beta a) Y1(beta r), whose traction
    V' - V/r = -beta [Y2(beta a) J2(beta r) - J2(beta a) Y2(beta r)] vanishes at r = a by
    construction and at r = b at a root. sigma_thetaz / (i mu) = x V.
    Returns (V, s_rtheta, s_thetaz) on ``r``.
    """
    from scipy import special

    r = np.asarray(r, dtype=float)
    q2 = w * w - x * x
    if q2 <= 1e-24 * max(1.0, w * w):  # T(0,1): beta = 0
        V, s_rt = r.copy(), np.zeros_like(r)
    else:
        q = math.sqrt(q2)
        ja, ya = special.jv(2, q * eta), special.yv(2, q * eta)
        V = ya * special.jv(1, q * r) - ja * special.yv(1, q * r)
        s_rt = -q * (ya * special.jv(2, q * r) - ja * special.yv(2, q * r))
    big = V[int(np.argmax(np.abs(V)))] if V.size else 1.0
    return V / big, s_rt / big, x * V / big


def torsional_energy_velocity_dimensionless(x: float, w: float, eta: float, points: int | None = None):
    """c_e / c_s = P / (T + V) of a pipe's T(0,n) by Gauss-Legendre quadrature over the
    wall, and T / V (kinetic over potential energy; 1 for a propagating mode)."""
    from ._shapes import section_quadrature

    r, wt = section_quadrature(x, w, eta, points)
    V, s_rt, s_tz = torsional_shape_dimensionless(x, w, eta, r)
    power = 0.5 * w * np.sum(wt * V * s_tz)
    kinetic = 0.25 * w * w * np.sum(wt * V * V)
    potential = 0.25 * np.sum(wt * (s_rt * s_rt + s_tz * s_tz))
    return float(power / (kinetic + potential)), float(kinetic / potential)
