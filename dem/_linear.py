"""Exact paths for linear (LTI) scenes: impulse response + convolution, and modal
superposition (the eigenvectors of the chain's stiffness matrix)."""

from __future__ import annotations

import threading
import weakref

import numpy as np
from scipy import fft as sfft
from scipy import linalg

from pochhammer.checks import require_positive
from signals import fast_fft_length

from ._modal_kernel import modal_propagate
from ._scene import Scene
from ._simulation import DEMError, SimulationResult, _check_memory, _run, _steps
from ._stability import stiffness_matrix

__all__ = ["impulse_responses", "linear_response", "convolve_spectra", "convolution_length",
           "modal_signals", "modal_response", "simulate_modal"]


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
        h0, _, _ = _run(scene, f0, exc_p, exc_dir, dt, steps, 1)
    f1 = np.zeros((steps + 2, 1))
    f1[1, 0] = 1.0
    h1, _, _ = _run(scene, f1, exc_p, exc_dir, dt, steps + 1, 1)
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
    size = convolution_length(g, n)
    y = convolve_spectra(h, sfft.rfft(np.ascontiguousarray(g.T), size), size)  # (runs, steps, sensors)
    if np.any(f[0] != 0.0):
        if h0 is None:
            raise ValueError("forces are nonzero at step 0: compute h0 (at_step_zero=True)")
        y += f[0][:, None, None] * h0[None, :, :]
    return y[0] if single else y


def convolution_length(forces, n: int) -> int:
    """The FFT length for the first n outputs of a convolution with ``forces`` (steps,
    runs): only those outputs are kept, so n + (the forces' support) - 1 points suffice;
    short excitations (tone bursts) make it about half as long as a full convolution."""
    nz = np.flatnonzero(np.any(forces != 0.0, axis=1))
    support = int(nz[-1]) + 1 if nz.size else 1
    return fast_fft_length(n + support - 1)


def convolve_spectra(h, G, size: int):
    """The first h.shape[0] samples of each run's forces (given by their spectra G,
    (n_runs, size // 2 + 1), of the forces zero-padded to ``size``) convolved with each
    sensor's impulse response h (steps + 1, n_sensors): (n_runs, steps + 1, n_sensors).
    Every transform runs along a contiguous axis."""
    n = h.shape[0]
    H = sfft.rfft(np.ascontiguousarray(h.T), size)  # (sensors, freq)
    P = _product_buffer((G.shape[0], H.shape[0], H.shape[1]))
    np.multiply(G[:, None, :], H[None, :, :], out=P)
    y = sfft.irfft(P, size, overwrite_x=True)[:, :, :n]  # (runs, sensors, steps)
    return np.moveaxis(y, 1, 2)


_workspace = threading.local()


_WORKSPACE_MAX_BYTES = 64 * 2**20  # larger products are allocated per call, not kept


def _product_buffer(shape):
    """A per-thread buffer for the product spectrum, reused across calls: a fresh array of
    a few MB is page-faulted in on every call, which took as long as the inverse FFT
    (2.2 instead of 3.5 ms for the study's 11 bursts). At most 64 MiB is kept per thread."""
    buf = getattr(_workspace, "product", None)
    if buf is None or buf.shape != shape:
        buf = np.empty(shape, dtype=complex)
        if buf.nbytes <= _WORKSPACE_MAX_BYTES:
            _workspace.product = buf
    return buf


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
    modal_propagate(w, modes[particle], modes[sensor_particle], f, dt, u, v)
    return u, v


def simulate_modal(scene: Scene, *, duration: float, dt: float) -> SimulationResult:
    """Run a linear axial scene with the exact modal propagator instead of Verlet.

    The scene must be linear (:attr:`Scene.is_linear`), with one axial
    :class:`ForceHistory` excitation and axial displacement or velocity sensors. Returns a
    :class:`SimulationResult` like :func:`simulate` (``kernel`` "modal"), every step
    recorded. No stability limit and no phase error: the only approximation is the force's
    linear interpolation between the steps t_n = n dt.
    """
    import time

    if not scene.is_linear:
        raise ValueError("simulate_modal needs a linear scene (normal springs and OverlapRemoval only)")
    if len(scene.excitations) != 1 or scene.excitations[0].direction != "axial":
        raise ValueError(f"simulate_modal needs exactly one axial force excitation, the scene has "
                         f"{len(scene.excitations)}")
    for sensor in scene.sensors:
        if sensor.quantity not in ("displacement", "velocity") or sensor.direction != "axial":
            raise ValueError(f"simulate_modal records axial displacement or velocity, not {sensor!r}")
    duration = require_positive("duration", duration)
    dt = require_positive("dt", dt)
    steps = _steps(duration, dt)
    _check_memory(scene, duration, dt, steps, 1)
    exc = scene.excitations[0]
    force = exc.sampled(dt, steps)
    start = time.perf_counter()
    cols = []
    for sensor in scene.sensors:
        u, v = modal_signals(scene, exc.particle, sensor.particle, force, dt)
        cols.append(u if sensor.quantity == "displacement" else v)
    data = np.column_stack(cols) if cols else np.empty((steps + 1, 0))
    if not np.all(np.isfinite(data)):
        raise DEMError(f"the modal run reached a non-finite state (forces up to "
                       f"{float(np.max(np.abs(force))):.3g} N overflow a double)")
    return SimulationResult(np.arange(steps + 1) * dt, data, scene.sensors, dt, steps, "modal",
                            time.perf_counter() - start)


_MODAL_CACHE: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _modal_basis(scene: Scene):
    """Modal angular frequencies (rad/s; the rigid mode set to 0) and mass-normalised mode
    shapes M^-1/2 phi (rows: particles), computed once per scene (scenes are frozen)."""
    if scene not in _MODAL_CACHE:
        Kmat, m = stiffness_matrix(scene)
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
    Kmat, m = stiffness_matrix(scene)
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
