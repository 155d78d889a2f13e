"""The stability limit of velocity Verlet for a scene, and the default time step.

Verlet (leapfrog) is stable for dt < 2 / omega_max, omega_max the highest eigenfrequency
of the linearised scene (for a nearest-neighbour chain at most 2 sqrt(K_n/m)).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import linalg

from pochhammer.checks import require_positive

from ._effects import ShearSpring
from ._scene import Scene

__all__ = ["DEFAULT_DT_FRACTION", "DENSE_EIG_MAX_DOF", "omega_max", "critical_timestep",
           "resolve_dt", "stiffness_matrix"]

#: dt=None means this fraction of the stability limit 2/omega_max.
DEFAULT_DT_FRACTION = 0.5
#: Largest chain (degrees of freedom) for which the stability limit is computed from the
#: exact highest eigenvalue by a dense solver; above it a Gershgorin bound (rigorous, a
#: little conservative) is used. Nearest-neighbour axial chains are always exact.
DENSE_EIG_MAX_DOF = 3000


def stiffness_matrix(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """Linearised stiffness and mass diagonal about the built state (axial, or planar
    x/y/theta with shear springs)."""
    p = scene.particles
    n = p.count
    shear = scene.effect(ShearSpring)
    dof = 3 if shear else 1
    Kmat = np.zeros((dof * n, dof * n))
    for (i, j), kn in zip(scene.pairs, scene.stiffness):
        a, b = dof * i, dof * j
        Kmat[a, a] += kn
        Kmat[b, b] += kn
        Kmat[a, b] -= kn
        Kmat[b, a] -= kn
        if shear:
            ks = shear.ratio * kn
            idx = [a + 1, a + 2, b + 1, b + 2]
            g = np.array([-1.0, -p.radii[i], 1.0, -p.radii[j]])
            Kmat[np.ix_(idx, idx)] += ks * np.outer(g, g)
    if shear:
        m = np.repeat(p.masses, 3)
        m[2::3] = 0.4 * p.masses * p.radii ** 2
    else:
        m = p.masses.copy()
    return Kmat, m


def omega_max(scene: Scene) -> float:
    """Highest angular eigenfrequency of the linearised scene (rad/s), or an upper bound."""
    p = scene.particles
    nn = (scene.pairs.shape[0] == p.count - 1 and np.all(scene.pairs[:, 1] - scene.pairs[:, 0] == 1))
    if scene.effect(ShearSpring) is None and nn:
        kn = scene.stiffness
        s = 1.0 / np.sqrt(p.masses)
        diag = np.zeros(p.count)
        diag[:-1] += kn
        diag[1:] += kn
        diag *= s * s
        off = -kn * s[:-1] * s[1:]
        lam = linalg.eigh_tridiagonal(diag, off, eigvals_only=True,
                                      select="i", select_range=(p.count - 1, p.count - 1))
        return float(math.sqrt(lam[-1]))
    Kmat, m = stiffness_matrix(scene)
    s = 1.0 / np.sqrt(m)
    A = Kmat * s[:, None] * s[None, :]
    if A.shape[0] <= DENSE_EIG_MAX_DOF:
        return float(math.sqrt(max(linalg.eigvalsh(A)[-1], 0.0)))
    return float(math.sqrt(np.max(np.sum(np.abs(A), axis=1))))  # Gershgorin


def critical_timestep(scene: Scene) -> float:
    """Stability limit of velocity Verlet, 2 / omega_max (s).

    Damping is not included (it lowers the limit slightly for mass-proportional damping);
    the default step ``DEFAULT_DT_FRACTION`` of it leaves room for that.
    """
    return 2.0 / omega_max(scene)


def resolve_dt(scene: Scene, dt) -> float:
    """dt (s) checked against the stability limit; None means the default fraction."""
    limit = critical_timestep(scene)
    if dt is None:
        return DEFAULT_DT_FRACTION * limit
    dt = require_positive("dt", dt)
    if dt >= limit:
        raise ValueError(f"dt={dt!r} s must be below the stability limit {limit:.6g} s "
                         f"(2/omega_max of this scene)")
    return dt
