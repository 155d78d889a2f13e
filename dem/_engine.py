"""The engine: stability limit, kernel choice, simulation, and the exact paths for linear
(LTI) scenes: impulse response + convolution, and modal superposition."""

from __future__ import annotations

import math
import time
import weakref
from dataclasses import dataclass

import numpy as np
from scipy import fft as sfft
from scipy import linalg

from pochhammer._validation import require_positive

from . import _kernels as K
from ._effects import Damping, Friction, Gravity, ShearSpring, StrengthLimits
from ._scene import Scene

__all__ = ["DEFAULT_DT_FRACTION", "critical_timestep", "resolve_dt", "simulate",
           "SimulationResult", "DEMError", "linear_response", "impulse_responses",
           "modal_response", "modal_signals"]

#: dt=None means this fraction of the stability limit 2/omega_max.
DEFAULT_DT_FRACTION = 0.5
#: Largest chain (degrees of freedom) for which the stability limit is computed from the
#: exact highest eigenvalue by a dense solver; above it a Gershgorin bound (rigorous, a
#: little conservative) is used. Nearest-neighbour axial chains are always exact.
DENSE_EIG_MAX_DOF = 3000


class DEMError(RuntimeError):
    """A kernel reported a failure (status code), e.g. a non-finite state."""


def _stiffness_matrix(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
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
    Kmat, m = _stiffness_matrix(scene)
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


def _steps(duration, dt) -> int:
    duration = require_positive("duration", duration)
    return max(1, int(math.ceil(duration / dt - 1e-9)))


def _sensor_arrays(sensors):
    sp = np.array([s.particle for s in sensors], dtype=np.int64)
    sq = np.array([K.SENSOR_CODES[s.quantity] for s in sensors], dtype=np.int64)
    sd = np.array([0 if s.direction == "axial" else 1 for s in sensors], dtype=np.int64)
    return sp, sq, sd


def _run(scene, fext, exc_p, exc_dir, dt, steps, every, sensors, fixed=None, vfix=None,
         vprof=None):
    sp, sq, sd = _sensor_arrays(sensors)
    out = np.zeros((steps // every + 1, sp.size))
    p = scene.particles
    pi = np.ascontiguousarray(scene.pairs[:, 0])
    pj = np.ascontiguousarray(scene.pairs[:, 1])
    d0 = p.positions[pj] - p.positions[pi]
    off0 = p.radii[pi] + p.radii[pj] - d0 - scene.initial_overlap  # overlap_0 - u_int
    t0 = time.perf_counter()
    if scene.is_linear and fixed is None:
        offset = scene.stiffness * off0
        status = K.axial_linear(1.0 / p.masses, pi, pj, scene.stiffness, offset, exc_p, fext,
                                dt, steps, every, sp, sq, out)
        kernel = "axial-linear"
    else:
        shear = scene.effect(ShearSpring)
        lim = scene.effect(StrengthLimits)
        fr = scene.effect(Friction)
        dmp = scene.effect(Damping)
        g = scene.effect(Gravity)
        flags = np.array([shear is not None, lim is not None, fr is not None], dtype=np.bool_)
        params = np.array([lim.cohesion if lim else 0.0, lim.tensile if lim else 0.0,
                           fr.coefficient if fr else 0.0])
        ks = scene.stiffness * (shear.ratio if shear else 0.0)
        grav = np.array([g.axial, g.lateral]) if g else np.zeros(2)
        fixed = np.zeros(p.count, dtype=np.int64) if fixed is None else fixed
        vfix = np.zeros(p.count) if vfix is None else vfix
        vprof = np.ones(steps + 1) if vprof is None else vprof
        state = np.zeros((p.count, 3))
        status = K.planar_general(d0, off0, p.radii, p.masses, pi, pj, scene.stiffness, ks,
                                  flags, params,
                                  dmp.mass_proportional if dmp else 0.0, dmp.local if dmp else 0.0,
                                  grav, fixed, vfix, vprof, exc_p, exc_dir, fext, dt, steps, every,
                                  sp, sq, sd, out, state)
        kernel = "planar-general"
    elapsed = time.perf_counter() - t0
    if status != K.STATUS_OK:
        raise DEMError(f"the {kernel} kernel stopped with status {status} (non-finite state) "
                       f"at dt={dt:g} s")
    return out, kernel, elapsed


def _excitation_arrays(scene, dt, steps):
    exc = scene.excitations
    fext = np.zeros((steps + 1, len(exc)))
    for e, h in enumerate(exc):
        fext[:, e] = h.sampled(dt, steps)
    exc_p = np.array([h.particle for h in exc], dtype=np.int64)
    exc_dir = np.array([0 if h.direction == "axial" else 1 for h in exc], dtype=np.int64)
    return fext, exc_p, exc_dir


def simulate(scene: Scene, *, duration: float, dt: float | None = None,
             record_every: int = 1) -> SimulationResult:
    """Integrate the scene for ``duration`` (s) and return its sensor signals.

    ``dt=None`` uses ``DEFAULT_DT_FRACTION`` of :func:`critical_timestep`; a dt at or above
    the limit is refused. Sensors are recorded every ``record_every`` steps.
    """
    if not scene.sensors:
        raise ValueError("the scene has no sensors: nothing would be recorded")
    if not isinstance(record_every, (int, np.integer)) or record_every < 1:
        raise ValueError(f"record_every={record_every!r} must be an integer >= 1")
    dt = resolve_dt(scene, dt)
    steps = _steps(duration, dt)
    fext, exc_p, exc_dir = _excitation_arrays(scene, dt, steps)
    out, kernel, elapsed = _run(scene, fext, exc_p, exc_dir, dt, steps, record_every, scene.sensors)
    times = np.arange(out.shape[0]) * dt * record_every
    return SimulationResult(times, out, scene.sensors, dt, steps, kernel, elapsed)


def impulse_responses(scene: Scene, particle: int, *, steps: int, dt: float,
                      at_step_zero: bool = True):
    """Discrete impulse responses of a linear scene's sensors to an axial force on
    ``particle``: (h0, h), each (steps + 1, n_sensors).

    h0 answers a unit force at step 0 only; h[m] answers a unit force at any later step k,
    observed at step k + m. (Velocity Verlet gives a force at t = 0 half the effect of a
    force at a later step, so the two differ.) With ``at_step_zero=False`` h0 is not
    computed (None): enough for forces that vanish at t = 0, such as tone bursts.
    """
    if not scene.is_linear:
        raise ValueError("impulse responses need a linear scene (only normal springs and "
                         f"OverlapRemoval); this scene lists {[type(e).__name__ for e in scene.effects]}")
    exc_p = np.array([particle], dtype=np.int64)
    exc_dir = np.zeros(1, dtype=np.int64)
    h0 = None
    if at_step_zero:
        f0 = np.zeros((steps + 1, 1))
        f0[0, 0] = 1.0
        h0, _, _ = _run(scene, f0, exc_p, exc_dir, dt, steps, 1, scene.sensors)
    f1 = np.zeros((steps + 2, 1))
    f1[1, 0] = 1.0
    h1, _, _ = _run(scene, f1, exc_p, exc_dir, dt, steps + 1, 1, scene.sensors)
    return h0, h1[1:]


def linear_response(h0, h, forces):
    """Sensor signals for force sequences by convolution with the impulse responses.

    forces : (steps + 1,) or (steps + 1, n_runs) force on the excited particle at each step.
    Returns (steps + 1, n_sensors) or (n_runs, steps + 1, n_sensors). Exact for the
    discrete integrator up to FFT round-off.
    """
    f = np.asarray(forces, dtype=float)
    single = f.ndim == 1
    f = f[:, None] if single else f
    n = h.shape[0]
    if f.shape[0] != n:
        raise ValueError(f"forces have {f.shape[0]} steps; the impulse responses {n}")
    g = f.copy()
    g[0] = 0.0
    # only the first n outputs are kept, so the FFT needs n + (support of g) - 1 points:
    # short excitations (tone bursts) make it about half as long as a full convolution
    nz = np.flatnonzero(np.any(g != 0.0, axis=1))
    support = int(nz[-1]) + 1 if nz.size else 1
    size = sfft.next_fast_len(n + support - 1, real=True)
    H = sfft.rfft(h, size, axis=0)  # (freq, sensors)
    G = sfft.rfft(g, size, axis=0)  # (freq, runs)
    y = sfft.irfft(G[:, :, None] * H[:, None, :], size, axis=0)[:n]  # (steps, runs, sensors)
    if np.any(f[0] != 0.0):
        if h0 is None:
            raise ValueError("forces are nonzero at step 0: compute h0 (at_step_zero=True)")
        y += f[0][None, :, None] * h0[:, None, :]
    y = np.moveaxis(y, 1, 0)
    return y[0] if single else y


def modal_signals(scene: Scene, particle: int, sensor_particle: int, forces, dt: float):
    """Exact displacement and velocity (m, m/s) at ``sensor_particle`` of a linear chain,
    for an axial force on ``particle`` given at t_n = n dt and linear between samples.

    Modal superposition with an exact per-step propagator (``modal_propagate``): no
    stability limit and no accumulating phase error, unlike velocity Verlet; the only
    approximation is the linear interpolation of the force. Axial linear scenes only.
    """
    if not scene.is_linear:
        raise ValueError("modal_signals needs a linear scene (normal springs and OverlapRemoval only)")
    n = scene.particles.count
    for name, idx in (("particle", particle), ("sensor_particle", sensor_particle)):
        if not 0 <= idx < n:
            raise ValueError(f"{name}={idx} does not exist (the scene has particles 0..{n - 1})")
    dt = require_positive("dt", dt)
    f = np.ascontiguousarray(forces, dtype=float)
    if f.ndim != 1 or f.size < 2:
        raise ValueError(f"forces must be a 1-D sequence of at least 2 samples, got shape {f.shape}")
    w, modes = _modal_basis(scene)
    u = np.empty(f.size)
    v = np.empty(f.size)
    K.modal_propagate(w, modes[particle], modes[sensor_particle], f, dt, u, v)
    return u, v


_MODAL_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _modal_basis(scene: Scene):
    """Modal angular frequencies (rad/s; the rigid mode set to 0) and mass-normalised mode
    shapes M^-1/2 phi (rows: particles), computed once per scene (scenes are frozen)."""
    if scene not in _MODAL_CACHE:
        Kmat, m = _stiffness_matrix(scene)
        s = 1.0 / np.sqrt(m)
        lam, phi = linalg.eigh(Kmat * s[:, None] * s[None, :])
        w = np.sqrt(np.clip(lam, 0.0, None))
        w[w < 1e-9 * w.max()] = 0.0
        _MODAL_CACHE[scene] = (w, np.ascontiguousarray(phi * s[:, None]))
    return _MODAL_CACHE[scene]


def modal_response(scene: Scene, particle: int, sensor_particle: int, times, burst_integrals):
    """Exact continuous-time displacement and velocity of a linear chain at
    ``sensor_particle`` for t after a force f(t) of compact support has ended.

    burst_integrals(omegas) must return (C, S, I0, I1): integrals of f(t) cos(w t),
    f(t) sin(w t), f and t f over the support. Modal superposition of the generalised
    eigenproblem K phi = w^2 M phi (Duhamel's integral per mode; the rigid mode included).
    Returns (u, v) at ``times`` (s).
    """
    Kmat, m = _stiffness_matrix(scene)
    s = 1.0 / np.sqrt(m)
    lam, phi = linalg.eigh(Kmat * s[:, None] * s[None, :])
    lam = np.clip(lam, 0.0, None)
    w = np.sqrt(lam)
    b = phi[particle] * s[particle]          # modal force per unit f
    c = phi[sensor_particle] * s[sensor_particle]  # modal to physical at the sensor
    t = np.asarray(times, dtype=float)[:, None]
    rigid = w < 1e-9 * w.max()
    wk = np.where(rigid, 1.0, w)
    C, S, I0, I1 = burst_integrals(wk)
    eta = (np.sin(wk * t) * C - np.cos(wk * t) * S) / wk
    deta = np.cos(wk * t) * C + np.sin(wk * t) * S
    eta = np.where(rigid, t * I0 - I1, eta)
    deta = np.where(rigid, I0, deta)
    return (eta * b * c).sum(axis=1), (deta * b * c).sum(axis=1)
