"""Compiled steppers (Numba). Kernels never raise: they return a status code.

Both integrate with velocity Verlet (kick-drift-kick) at a fixed step; the external force
is sampled at the step times. Sensor codes: 0 displacement, 1 velocity, 2 acceleration,
3 contact force (sum of contact forces on the particle); direction 0 axial, 1 lateral.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._layout import (FLAG_FRICTION, FLAG_LIMITS, FLAG_SHEAR, P_COHESION, P_FRICTION,
                      P_GRAVITY_AXIAL, P_GRAVITY_LATERAL, P_LOCAL_DAMPING, P_MASS_DAMPING,
                      P_SHEAR_RATIO, P_TENSILE)

STATUS_OK = 0
STATUS_NONFINITE = 1  # a state variable became inf or NaN

SENSOR_CODES = {"displacement": 0, "velocity": 1, "acceleration": 2, "contact_force": 3}


@numba.njit(cache=True, nogil=True)
def _axial_forces(u, pi, pj, kn, offset, fc):
    fc[:] = 0.0
    for c in range(pi.shape[0]):
        i = pi[c]
        j = pj[c]
        # compression positive: F = K_n (overlap - u_int), overlap = overlap_0 - (u_j - u_i)
        F = offset[c] - kn[c] * (u[j] - u[i])
        fc[i] -= F
        fc[j] += F


@numba.njit(cache=True, nogil=True)
def axial_linear(inv_m, pi, pj, kn, offset, exc_p, fext, dt, steps, every, sens_p, sens_q, out):
    """1-D chain of linear normal springs. ``offset`` = K_n (overlap_0 - u_int) per contact.

    fext has shape (steps + 1, n_exc): the force on particle exc_p[e] at t_n = n dt.
    out has shape (steps // every + 1, n_sens) and receives the sensors every ``every``
    steps. Returns the status.
    """
    n = inv_m.shape[0]
    u = np.zeros(n)
    v = np.zeros(n)
    a = np.empty(n)
    fc = np.empty(n)
    _axial_forces(u, pi, pj, kn, offset, fc)
    for i in range(n):
        a[i] = fc[i] * inv_m[i]
    for e in range(exc_p.shape[0]):
        a[exc_p[e]] += fext[0, e] * inv_m[exc_p[e]]
    _record_axial(u, v, a, fc, sens_p, sens_q, out, 0)
    half = 0.5 * dt
    for s in range(1, steps + 1):
        for i in range(n):
            v[i] += half * a[i]
            u[i] += dt * v[i]
        _axial_forces(u, pi, pj, kn, offset, fc)
        for i in range(n):
            a[i] = fc[i] * inv_m[i]
        for e in range(exc_p.shape[0]):
            a[exc_p[e]] += fext[s, e] * inv_m[exc_p[e]]
        for i in range(n):
            v[i] += half * a[i]
        if s % every == 0:
            _record_axial(u, v, a, fc, sens_p, sens_q, out, s // every)
    return _status(u, v)


@numba.njit(cache=True, nogil=True)
def _with_forces(a, i, s, exc_p, fext, inv_m):
    """Particle i's acceleration ``a`` (from its contacts) plus each external force on it
    at step s, added one by one in the order of the excitations, as axial_linear adds
    them."""
    for e in range(exc_p.shape[0]):
        if exc_p[e] == i:
            a += fext[s, e] * inv_m[i]
    return a


@numba.njit(cache=True, nogil=True)
def axial_chain(inv_m, kn, offset, exc_p, fext, dt, steps, every, sens_p, sens_q, out):
    """:func:`axial_linear` for a nearest-neighbour chain (contact c joins particles c and
    c + 1): the same arithmetic in the same order (the same numbers, tested; only the sign
    of a zero may differ), in two branch-free passes over contiguous arrays per step
    instead of six and a scatter.

    One pass computes each particle's acceleration, both half kicks (this step's second,
    the next step's first) and the drift; the other the contact forces. The particles
    with an external force are done again after the first pass, their forces added as
    axial_linear adds them. Only the mid-step velocity and two displacement buffers
    (swapped each step) are stored: the sensors' velocity, acceleration and contact force
    are formed, by the same operations, before the pass that would overwrite what they
    read.
    """
    n = inv_m.shape[0]
    n_exc = exc_p.shape[0]
    u = np.zeros(n)
    u_next = np.zeros(n)
    v_mid = np.zeros(n)  # v + (dt/2) a before this step's force: the next kick's start
    F = np.zeros(n + 1)  # F[c + 1]: contact c; F[0] = F[n] = 0 (the free ends)
    v_exc = np.zeros(n_exc)  # an excited particle's v_mid before the pass overwrites it
    half = 0.5 * dt
    kick = 0.0  # step 0: no kick and no drift, only the forces and the record
    # compression positive: F = K_n (overlap - u_int), as in _axial_forces
    has_offset = False
    for c in range(n - 1):
        F[c + 1] = offset[c] - kn[c] * (u[c + 1] - u[c])
        if offset[c] != 0.0:
            has_offset = True
    for s in range(0, steps + 1):
        if s % every == 0:
            row = s // every
            for k in range(sens_p.shape[0]):
                i = sens_p[k]
                q = sens_q[k]
                fc = (0.0 + F[i]) - F[i + 1]
                ai = _with_forces(fc * inv_m[i], i, s, exc_p, fext, inv_m)
                if q == 0:
                    out[row, k] = u[i]
                elif q == 1:
                    out[row, k] = v_mid[i] + kick * ai
                elif q == 2:
                    out[row, k] = ai
                else:
                    out[row, k] = fc
        if s == steps:
            break  # recorded; no drift past the end (the status checks the last state)
        for e in range(n_exc):
            v_exc[e] = v_mid[exc_p[e]]
        # axial_linear's (0.0 + F[i]) and its zero external force change only the sign of
        # a zero: left out of this pass, they cost 15 % of the kernel's time
        for i in range(n):
            ai = (F[i] - F[i + 1]) * inv_m[i]
            w = (v_mid[i] + kick * ai) + half * ai
            v_mid[i] = w
            u_next[i] = u[i] + dt * w
        for e in range(n_exc):  # the excited particles again (each once), with their forces
            i = exc_p[e]
            first = True
            for e2 in range(e):
                if exc_p[e2] == i:
                    first = False
            if first:
                ai = _with_forces(((0.0 + F[i]) - F[i + 1]) * inv_m[i], i, s, exc_p, fext, inv_m)
                w = (v_exc[e] + kick * ai) + half * ai
                v_mid[i] = w
                u_next[i] = u[i] + dt * w
        u, u_next = u_next, u
        if has_offset:
            for c in range(n - 1):
                F[c + 1] = offset[c] - kn[c] * (u[c + 1] - u[c])
        else:  # 0.0 - x is -x but for the sign of a zero
            for c in range(n - 1):
                F[c + 1] = -(kn[c] * (u[c + 1] - u[c]))
        kick = half
    return _status(u, v_mid)


@numba.njit(cache=True, nogil=True)
def _status(u, v):
    """STATUS_OK, or STATUS_NONFINITE if a displacement or velocity is inf or NaN."""
    for i in range(u.shape[0]):
        if not (math.isfinite(u[i]) and math.isfinite(v[i])):
            return STATUS_NONFINITE
    return STATUS_OK


@numba.njit(cache=True, nogil=True)
def _record_axial(u, v, a, fc, sens_p, sens_q, out, row):
    for k in range(sens_p.shape[0]):
        i = sens_p[k]
        q = sens_q[k]
        if q == 0:
            out[row, k] = u[i]
        elif q == 1:
            out[row, k] = v[i]
        elif q == 2:
            out[row, k] = a[i]
        else:
            out[row, k] = fc[i]


@numba.njit(cache=True)
def _planar_forces(contacts, radii, flags, params, disp, incr, state, forces):
    """Contact forces of the planar kernel; updates shear forces and bonds in place.

    contacts = (pi, pj, d0, off0, kn): pair indices, built centre distance, overlap_0 - u_int
    and K_n per contact. flags/params: the effects' slots (``dem._layout``).
    disp = (ux, uy, th); incr = (dux, duy, dth), this step's increments (incremental
    shear); state = (fs, bonded) per contact; forces = (fx, fy, tq, cx, cy) per particle,
    cx/cy the contact forces alone (what a contact_force sensor reads).
    """
    pi, pj, d0, off0, kn = contacts
    ux, uy, th = disp
    dux, duy, dth = incr
    fs, bonded = state
    fx, fy, tq, cx, cy = forces
    shear, limits, friction = flags[FLAG_SHEAR], flags[FLAG_LIMITS], flags[FLAG_FRICTION]
    ratio = params[P_SHEAR_RATIO]
    C, T, mu = params[P_COHESION], params[P_TENSILE], params[P_FRICTION]
    fx[:] = 0.0
    fy[:] = 0.0
    tq[:] = 0.0
    for c in range(pi.shape[0]):
        i = pi[c]
        j = pj[c]
        du = ux[j] - ux[i]
        dy = uy[j] - uy[i]
        dx = d0[c] + du
        L = math.sqrt(dx * dx + dy * dy)
        # elongation L - d0 without cancellation (displacements are tiny against d0)
        elong = (2.0 * d0[c] * du + du * du + dy * dy) / (L + d0[c])
        nx = dx / L
        ny = dy / L
        tx = -ny
        ty = nx
        Fn = kn[c] * (off0[c] - elong)
        Fs = 0.0
        if shear:
            # relative tangential displacement of the contact point (j relative to i)
            dt_rel = ((dux[j] - dux[i]) * tx + (duy[j] - duy[i]) * ty
                      - radii[i] * dth[i] - radii[j] * dth[j])
            fs[c] -= (kn[c] * ratio) * dt_rel
            Fs = fs[c]
        if limits and bonded[c]:
            r2 = min(radii[i], radii[j]) ** 2
            if Fn < -T * r2 or abs(Fs) > C * r2:
                bonded[c] = False
        if limits and not bonded[c]:
            if Fn <= 0.0:  # an open unbonded contact carries nothing
                Fn = 0.0
                fs[c] = 0.0
                Fs = 0.0
            elif friction:
                lim = mu * Fn
                if abs(Fs) > lim:
                    fs[c] = lim if Fs > 0 else -lim
                    Fs = fs[c]
            else:
                fs[c] = 0.0
                Fs = 0.0
        # Fn > 0 pushes j along +n; the shear force Fs acts on j along +t
        fjx = Fn * nx + Fs * tx
        fjy = Fn * ny + Fs * ty
        fx[j] += fjx
        fy[j] += fjy
        fx[i] -= fjx
        fy[i] -= fjy
        tq[i] -= radii[i] * Fs
        tq[j] -= radii[j] * Fs
    cx[:] = fx
    cy[:] = fy


@numba.njit(cache=True)
def _half_kick(vx, vy, om, ax, ay, al, half, imposed, v_imposed):
    """Half a velocity step; imposed particles take their axial speed v_imposed and no
    lateral or rotational speed."""
    for i in range(vx.shape[0]):
        vx[i] += half * ax[i]
        vy[i] += half * ay[i]
        om[i] += half * al[i]
        if imposed[i]:
            vx[i] = v_imposed[i]
            vy[i] = 0.0
            om[i] = 0.0


@numba.njit(cache=True)
def planar_general(bodies, contacts, flags, params, imposed, driven, excitation, dt, steps,
                   every, sensors, out, state_out):
    """Planar chain: axial x, lateral y and rotation per particle; effects by flags/params.

    bodies = (radii, mass); contacts = (pi, pj, d0, off0, kn) (see ``_planar_forces``);
    flags, params: the effects' slots (``dem._layout``); imposed[i] != 0: particle i's
    velocity is imposed, axially driven_velocity[s, e] for driven = (particles,
    driven_velocity) and 0 for the other imposed (held) particles; excitation = (exc_p,
    exc_dir, fext), fext[s, e] the force at t_s = s dt; sensors = (particles, quantity
    codes, direction codes). out (steps // every + 1, n_sensors) receives the sensors;
    state_out (n, 3) the final (ux, uy, theta). Returns the status.
    """
    radii, mass = bodies
    pi = contacts[0]
    drv_p, drv_v = driven
    exc_p, exc_dir, fext = excitation
    sens_p, sens_q, sens_dir = sensors
    alpha = params[P_MASS_DAMPING]
    lam = params[P_LOCAL_DAMPING]
    g_axial = params[P_GRAVITY_AXIAL]
    g_lateral = params[P_GRAVITY_LATERAL]
    n = radii.shape[0]
    inertia = 0.4 * mass * radii * radii
    ux = np.zeros(n)
    uy = np.zeros(n)
    th = np.zeros(n)
    vx = np.zeros(n)
    vy = np.zeros(n)
    om = np.zeros(n)
    ax = np.zeros(n)
    ay = np.zeros(n)
    al = np.zeros(n)
    dux = np.zeros(n)
    duy = np.zeros(n)
    dth = np.zeros(n)
    fx = np.empty(n)
    fy = np.empty(n)
    tq = np.empty(n)
    cx = np.empty(n)
    cy = np.empty(n)
    v_imposed = np.zeros(n)
    fs = np.zeros(pi.shape[0])
    bonded = np.ones(pi.shape[0], dtype=np.bool_)
    disp = (ux, uy, th)
    incr = (dux, duy, dth)
    state = (fs, bonded)
    forces = (fx, fy, tq, cx, cy)
    half = 0.5 * dt
    for s in range(0, steps + 1):
        for e in range(drv_p.shape[0]):
            v_imposed[drv_p[e]] = drv_v[s, e]
        if s > 0:
            _half_kick(vx, vy, om, ax, ay, al, half, imposed, v_imposed)
            for i in range(n):
                dux[i] = dt * vx[i]
                duy[i] = dt * vy[i]
                dth[i] = dt * om[i]
                ux[i] += dux[i]
                uy[i] += duy[i]
                th[i] += dth[i]
        _planar_forces(contacts, radii, flags, params, disp, incr, state, forces)
        for e in range(exc_p.shape[0]):
            if exc_dir[e] == 0:
                fx[exc_p[e]] += fext[s, e]
            else:
                fy[exc_p[e]] += fext[s, e]
        for i in range(n):
            fx[i] += mass[i] * g_axial
            fy[i] += mass[i] * g_lateral
            if alpha > 0.0:  # with the half-step velocity (explicit)
                fx[i] -= alpha * mass[i] * vx[i]
                fy[i] -= alpha * mass[i] * vy[i]
                tq[i] -= alpha * inertia[i] * om[i]
            if lam > 0.0:
                fx[i] -= lam * abs(fx[i]) * np.sign(vx[i])
                fy[i] -= lam * abs(fy[i]) * np.sign(vy[i])
                tq[i] -= lam * abs(tq[i]) * np.sign(om[i])
            ax[i] = fx[i] / mass[i]
            ay[i] = fy[i] / mass[i]
            al[i] = tq[i] / inertia[i]
        if s > 0:
            _half_kick(vx, vy, om, ax, ay, al, half, imposed, v_imposed)
        if s % every == 0:
            row = s // every
            for k in range(sens_p.shape[0]):
                i = sens_p[k]
                q = sens_q[k]
                lat = sens_dir[k] == 1
                if q == 0:
                    out[row, k] = uy[i] if lat else ux[i]
                elif q == 1:
                    out[row, k] = vy[i] if lat else vx[i]
                elif q == 2:
                    out[row, k] = ay[i] if lat else ax[i]
                else:
                    out[row, k] = cy[i] if lat else cx[i]
    for i in range(n):
        state_out[i, 0] = ux[i]
        state_out[i, 1] = uy[i]
        state_out[i, 2] = th[i]
        if not (math.isfinite(ux[i]) and math.isfinite(uy[i]) and math.isfinite(vx[i])):
            return STATUS_NONFINITE
    return STATUS_OK
