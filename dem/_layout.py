"""Where each effect's numbers go in the planar kernel's inputs (no Numba here).

The planar kernel takes its effects as two small arrays, ``flags`` (bool) and ``params``
(float), plus per-particle arrays for particles whose motion is imposed. Each effect
writes its own slots (``Effect.pack``), so what an effect means to the kernel is said in
one place: its class. The slot numbers below are the contract between the two.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["FLAG_SHEAR", "FLAG_LIMITS", "FLAG_FRICTION", "N_FLAGS", "P_SHEAR_RATIO",
           "P_COHESION", "P_TENSILE", "P_FRICTION", "P_MASS_DAMPING", "P_LOCAL_DAMPING",
           "P_GRAVITY_AXIAL", "P_GRAVITY_LATERAL", "N_PARAMS", "KernelInputs"]

FLAG_SHEAR, FLAG_LIMITS, FLAG_FRICTION = 0, 1, 2
N_FLAGS = 3

P_SHEAR_RATIO = 0      # K_s / K_n
P_COHESION = 1         # C, Pa
P_TENSILE = 2          # T, Pa
P_FRICTION = 3         # mu
P_MASS_DAMPING = 4     # alpha, 1/s
P_LOCAL_DAMPING = 5    # lambda
P_GRAVITY_AXIAL = 6    # m/s^2
P_GRAVITY_LATERAL = 7  # m/s^2
N_PARAMS = 8


@dataclass
class KernelInputs:
    """The planar kernel's effect inputs for one run, filled by the effects' ``pack``.

    ``imposed[i]`` is 1 for a particle whose velocity is imposed (held or driven): its
    lateral and rotational velocity are zero and its axial velocity at step s is
    ``driven_velocity[s, e]`` for the e-th driven particle, else 0.
    """

    particle_count: int
    dt: float
    steps: int
    flags: np.ndarray = field(init=False)
    params: np.ndarray = field(init=False)
    imposed: np.ndarray = field(init=False)
    driven: list = field(init=False)           # indices of the driven particles
    driven_velocity: list = field(init=False)  # their (steps + 1,) axial velocities

    def __post_init__(self):
        self.flags = np.zeros(N_FLAGS, dtype=np.bool_)
        self.params = np.zeros(N_PARAMS)
        self.imposed = np.zeros(self.particle_count, dtype=np.int64)
        self.driven = []
        self.driven_velocity = []

    def driven_arrays(self):
        """(particles (n_driven,), velocities (steps + 1, n_driven)) for the kernel."""
        p = np.array(self.driven, dtype=np.int64)
        v = np.zeros((self.steps + 1, p.size))
        for e, hist in enumerate(self.driven_velocity):
            v[:, e] = hist
        return p, v
