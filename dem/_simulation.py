"""Simulation: run a scene's kernel for a duration and return its sensor signals.

The engine chooses the kernel (``Scene.kernel_name``): the 1-D axial-linear kernel for a
linear scene, else the planar kernel, to which every listed effect packs its own inputs.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from pochhammer.checks import require_integer, require_positive

from . import _kernels as K
from ._effects import PrescribedVelocity
from ._layout import KernelInputs
from ._scene import Scene
from ._stability import resolve_dt

__all__ = ["simulate", "SimulationResult", "DEMError"]


class DEMError(RuntimeError):
    """The DEM engine could not deliver a result: a kernel reported a failure status
    (a non-finite state), or a calibration did not converge (:class:`CalibrationError`)."""


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Sensor signals of one run.

    Attributes
    ----------
    times : ndarray (n_rec,)
        s, from the start of the run.
    data : ndarray (n_rec, n_sensors)
        One column per sensor (units of its quantity).
    sensors : tuple of Sensor
    dt : float
        Integration step, s.
    steps : int
    kernel : str
    elapsed_s : float
        Wall time of the kernel call.
    """

    times: np.ndarray
    data: np.ndarray
    sensors: tuple
    dt: float
    steps: int
    kernel: str
    elapsed_s: float

    def signal(self, index: int = 0) -> np.ndarray:
        return self.data[:, index]

    def to_csv(self, path, *, header=None):
        cols = header or ["time_s"] + [f"{s.quantity}_{s.direction}_p{s.particle}" for s in self.sensors]
        np.savetxt(path, np.column_stack([self.times, self.data]), delimiter=",",
                   header=",".join(cols), comments="", fmt="%.17g")
        return path

    def plot(self, ax=None, *, index=0, label=None):
        """Plot one sensor against time (ms); returns the Line2D list."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7, 3))
        s = self.sensors[index]
        unit = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s$^2$",
                "contact_force": "N"}[s.quantity]
        lines = ax.plot(self.times * 1e3, self.data[:, index], lw=0.8, label=label)
        ax.set_xlabel("time (ms)")
        ax.set_ylabel(f"{s.quantity} (particle {s.particle}) ({unit})")
        ax.grid(alpha=0.3)
        return lines


#: Largest memory (bytes) one run may plan for: the sampled excitations and imposed
#: velocities (8 bytes per step each) and the recorded sensors (8 bytes per record each).
#: A run whose estimate exceeds it is refused before anything is allocated.
MEMORY_LIMIT = 2 * 2**30


def _check_memory(scene, duration, dt, steps, every) -> None:
    per_step = len(scene.excitations) + sum(isinstance(e, PrescribedVelocity) for e in scene.effects)
    need = 8.0 * (steps + 1) * per_step + 8.0 * (steps // every + 1) * len(scene.sensors)
    if not need <= MEMORY_LIMIT:
        raise ValueError(f"duration={duration!r} s at dt={dt:.4g} s is {steps} steps: the run "
                         f"would need about {need / 2**30:.3g} GiB, above dem's limit of "
                         f"{MEMORY_LIMIT / 2**30:.3g} GiB (dem._simulation.MEMORY_LIMIT); "
                         "shorten it, or record less often (record_every)")


def _steps(duration, dt) -> int:
    duration = require_positive("duration", duration)
    return max(1, int(math.ceil(duration / dt - 1e-9)))


def _sensor_arrays(sensors):
    sp = np.array([s.particle for s in sensors], dtype=np.int64)
    sq = np.array([K.SENSOR_CODES[s.quantity] for s in sensors], dtype=np.int64)
    sd = np.array([0 if s.direction == "axial" else 1 for s in sensors], dtype=np.int64)
    return sp, sq, sd


def _excitation_arrays(scene, dt, steps):
    exc = scene.excitations
    fext = np.zeros((steps + 1, len(exc)))
    for e, h in enumerate(exc):
        fext[:, e] = h.sampled(dt, steps)
    exc_p = np.array([h.particle for h in exc], dtype=np.int64)
    exc_dir = np.array([0 if h.direction == "axial" else 1 for h in exc], dtype=np.int64)
    return fext, exc_p, exc_dir


def _run(scene: Scene, fext, exc_p, exc_dir, dt: float, steps: int, every: int):
    """Run the scene's kernel; returns (sensor samples, kernel name, wall time in s)."""
    sp, sq, sd = _sensor_arrays(scene.sensors)
    out = np.zeros((steps // every + 1, sp.size))
    p = scene.particles
    pi = np.ascontiguousarray(scene.pairs[:, 0])
    pj = np.ascontiguousarray(scene.pairs[:, 1])
    d0 = p.positions[pj] - p.positions[pi]
    off0 = p.radii[pi] + p.radii[pj] - d0 - scene.initial_overlap  # overlap_0 - u_int
    kernel = scene.kernel_name
    t0 = time.perf_counter()
    if kernel == "axial-linear":
        offset = scene.stiffness * off0
        if scene.is_nearest_chain:  # the fused kernel: same arithmetic, no scatter
            status = K.axial_chain(1.0 / p.masses, np.ascontiguousarray(scene.stiffness), offset,
                                   exc_p, fext, dt, steps, every, sp, sq, out)
        else:
            status = K.axial_linear(1.0 / p.masses, pi, pj, scene.stiffness, offset, exc_p, fext,
                                    dt, steps, every, sp, sq, out)
    else:
        kin = KernelInputs(p.count, dt, steps)
        for effect in scene.effects:
            effect.pack(kin)
        status = K.planar_general((p.radii, p.masses), (pi, pj, d0, off0, scene.stiffness),
                                  kin.flags, kin.params, kin.imposed, kin.driven_arrays(),
                                  (exc_p, exc_dir, fext), dt, steps, every, (sp, sq, sd), out,
                                  np.zeros((p.count, 3)))
    elapsed = time.perf_counter() - t0
    if status != K.STATUS_OK:
        raise DEMError(f"the {kernel} kernel stopped with status {status} (non-finite state) "
                       f"at dt={dt:g} s")
    return out, kernel, elapsed


def simulate(scene: Scene, *, duration: float, dt: float | None = None,
             record_every: int = 1) -> SimulationResult:
    """Integrate the scene for ``duration`` (s) and return its sensor signals.

    ``dt=None`` uses ``DEFAULT_DT_FRACTION`` of :func:`critical_timestep`; a dt at or above
    the limit is refused. Sensors are recorded every ``record_every`` steps.
    """
    if not isinstance(scene, Scene):
        raise ValueError(f"scene={scene!r} must be a dem.Scene")
    if not scene.sensors:
        raise ValueError("the scene has no sensors: nothing would be recorded")
    record_every = require_integer("record_every", record_every, minimum=1)
    duration = require_positive("duration", duration)
    dt = resolve_dt(scene, dt)
    steps = _steps(duration, dt)
    _check_memory(scene, duration, dt, steps, record_every)
    fext, exc_p, exc_dir = _excitation_arrays(scene, dt, steps)
    out, kernel, elapsed = _run(scene, fext, exc_p, exc_dir, dt, steps, record_every)
    times = np.arange(out.shape[0]) * dt * record_every
    return SimulationResult(times, out, scene.sensors, dt, steps, kernel, elapsed)
