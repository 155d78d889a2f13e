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
           "resolve_dt", "stiffness_matrix", "accurate_dt", "MODAL_STEPS_PER_PERIOD",
           "VERLET_PHASE_ERROR"]

#: dt=None means this fraction of the stability limit 2/omega_max.
DEFAULT_DT_FRACTION = 0.5
#: Largest chain (degrees of freedom) for which the stability limit is computed from the
#: exact highest eigenvalue by a dense solver; above it a Gershgorin bound (rigorous, a
#: little conservative) is used. Nearest-neighbour axial chains are always exact.
DENSE_EIG_MAX_DOF = 3000


def _sparse_stiffness(scene: Scene):
    """Linearised stiffness (sparse CSR, memory linear in the contacts) and mass diagonal
    about the built state: axial, or planar x/y/theta with shear springs."""
    from scipy import sparse

    p = scene.particles
    n = p.count
    shear = scene.effect(ShearSpring)
    dof = 3 if shear else 1
    i, j = scene.pairs[:, 0], scene.pairs[:, 1]
    kn = np.asarray(scene.stiffness, dtype=float)
    a, b = dof * i, dof * j
    rows, cols, vals = [a, b, a, b], [a, b, b, a], [kn, kn, -kn, -kn]
    if shear:
        ks = shear.ratio * kn
        idx = [a + 1, a + 2, b + 1, b + 2]
        g = [-np.ones_like(kn), -p.radii[i], np.ones_like(kn), -p.radii[j]]
        for x in range(4):
            for y in range(4):
                rows.append(idx[x])
                cols.append(idx[y])
                vals.append(ks * g[x] * g[y])
        m = np.repeat(p.masses, 3)
        m[2::3] = 0.4 * p.masses * p.radii ** 2
    else:
        m = p.masses.copy()
    K = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(dof * n, dof * n))
    return K, m


def stiffness_matrix(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """Linearised stiffness (dense) and mass diagonal about the built state (axial, or planar
    x/y/theta with shear springs)."""
    K, m = _sparse_stiffness(scene)
    return K.toarray(), m


def omega_max(scene: Scene) -> float:
    """Highest angular eigenfrequency of the linearised scene (rad/s), or an upper bound.

    Exact for a nearest-neighbour axial chain (tridiagonal eigenvalue) and for scenes of at
    most :data:`DENSE_EIG_MAX_DOF` degrees of freedom (dense eigenvalues); above that a
    Gershgorin bound (rigorous, a little conservative) from the sparse matrix, so the memory
    stays linear in the number of contacts."""
    p = scene.particles
    if scene.effect(ShearSpring) is None and scene.is_nearest_chain:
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
    from scipy import sparse

    K, m = _sparse_stiffness(scene)
    scale = sparse.diags(1.0 / np.sqrt(m))
    A = (scale @ K @ scale).tocsr()  # M^-1/2 K M^-1/2
    if A.shape[0] <= DENSE_EIG_MAX_DOF:
        return float(math.sqrt(max(linalg.eigvalsh(A.toarray())[-1], 0.0)))
    return float(math.sqrt(np.max(np.asarray(abs(A).sum(axis=1)).ravel())))  # Gershgorin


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


#: accurate_dt for the exact modal propagator: steps per period of the burst frequency.
#: Its only error is the linear interpolation of the force between samples, which falls
#: as (f dt)^2: at 40 steps per period it is about 0.2 % of the far-end peak (measured by
#: ``pochhammer bench dem``: 0.3 % at 33 steps per period).
MODAL_STEPS_PER_PERIOD = 40
#: accurate_dt for velocity Verlet: the largest phase error omega t (omega dt)^2 / 24
#: allowed at the top of the burst's band (1 + 2/cycles) f over the whole run, radians.
VERLET_PHASE_ERROR = 3e-3


def accurate_dt(scene: Scene, frequency: float, duration: float, *, integrator: str = "modal",
                cycles: int = 5) -> float:
    """A time step (s) chosen for accuracy, not only stability, for a tone burst of
    ``frequency`` (Hz) and ``cycles`` over ``duration`` (s).

    "modal": 1 / (MODAL_STEPS_PER_PERIOD f). "verlet": the step whose accumulated phase
    error omega t (omega dt)^2 / 24 at the top of the burst's band is VERLET_PHASE_ERROR,
    and never above DEFAULT_DT_FRACTION of the stability limit. Both keep the far-end
    signal within 1 % of its peak of the exact chain solution (tested).
    """
    f = require_positive("frequency", frequency)
    t = require_positive("duration", duration)
    if integrator == "modal":
        return 1.0 / (MODAL_STEPS_PER_PERIOD * f)
    if integrator != "verlet":
        raise ValueError(f"integrator={integrator!r} must be 'modal' or 'verlet'")
    w = 2.0 * math.pi * f * (1.0 + 2.0 / cycles)
    dt = math.sqrt(24.0 * VERLET_PHASE_ERROR / (w ** 3 * t))
    return min(dt, DEFAULT_DT_FRACTION * critical_timestep(scene))
