"""Compiled exact modal propagator of a linear chain (Numba): no stability limit, no
phase error; the only approximation is the force's linear interpolation between samples."""

from __future__ import annotations

import math

import numba
import numpy as np


@numba.njit(cache=True, nogil=True)
def modal_propagate(w, b, c, f, dt, out_u, out_v):
    """Exact propagation of a linear chain's modes for a force that is linear between
    samples: eta'' + w^2 eta = b f(t), f(t_n) = f[n]. The sensor reads
    u = sum c eta, v = sum c eta' (out_u, out_v: one value per sample).

    w: modal angular frequencies (rad/s; 0 for the rigid mode), b: modal force per unit
    force, c: modal-to-sensor factor. No stability limit and no phase error: the only
    approximation is the force's linear interpolation between samples.
    """
    nm = w.shape[0]
    ns = f.shape[0]
    eta = np.zeros(nm)
    deta = np.zeros(nm)
    cs = np.empty(nm)
    s_over_w = np.empty(nm)   # sin(w dt) / w (dt for the rigid mode)
    w_sn = np.empty(nm)       # w sin(w dt)
    b_w2 = np.empty(nm)       # b / w^2 (0 for the rigid mode)
    for k in range(nm):
        if w[k] == 0.0:
            cs[k], s_over_w[k], w_sn[k], b_w2[k] = 1.0, dt, 0.0, 0.0
        else:
            cs[k] = math.cos(w[k] * dt)
            s_over_w[k] = math.sin(w[k] * dt) / w[k]
            w_sn[k] = w[k] * math.sin(w[k] * dt)
            b_w2[k] = b[k] / (w[k] * w[k])
    out_u[0] = 0.0
    out_v[0] = 0.0
    for n in range(ns - 1):
        slope = (f[n + 1] - f[n]) / dt
        su = 0.0
        sv = 0.0
        for k in range(nm):
            if b_w2[k] == 0.0 and w[k] == 0.0:  # rigid mode: integrate the force exactly
                eta[k] += deta[k] * dt + b[k] * (f[n] * dt * dt / 2 + slope * dt ** 3 / 6)
                deta[k] += b[k] * (f[n] * dt + slope * dt * dt / 2)
            else:
                # remove the particular solution of the linear force, rotate, add it back
                u = eta[k] - b_w2[k] * f[n]
                du = deta[k] - b_w2[k] * slope
                eta[k] = u * cs[k] + du * s_over_w[k] + b_w2[k] * f[n + 1]
                deta[k] = du * cs[k] - u * w_sn[k] + b_w2[k] * slope
            su += c[k] * eta[k]
            sv += c[k] * deta[k]
        out_u[n + 1] = su
        out_v[n + 1] = sv
