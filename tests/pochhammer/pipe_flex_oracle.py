"""An oracle for F(m,n) of a pipe, written apart from the tracer.

Gazis's (1959) frequency equation as printed: the 6x6 of the tractions (sigma_rr,
sigma_rtheta, sigma_rz) at r = eta and r = 1 of the six fields P(Z), P(W), SV(Z), SV(W),
SH(Z), SH(W), with (Z, W) = (J_m, Y_m) of the argument sqrt(c) r, or (I_m, K_m) of
sqrt(-c) r where c = alpha^2 or beta^2 is negative. The tractions are computed from the
displacements (sigma = lambda div u + 2 mu eps), not from traction formulas. It shares
nothing with the tracer: no entire basis, no Chebyshev tables, no Numba, no column
division. Its determinant carries Gazis's double factor B^2 (no sign change) and changes
form on the lines A = 0 and B = 0; roots are sought in the open x-intervals between them.
Double precision (SciPy, every column scaled to unit maximum: a positive factor) for the
scan, mpmath for the refinement.

Fields (radius in outer radii, x = k b, w = omega b / c_s, mu = 1; u_z carries i):
    P  (F, c = A): U = F',        V = -m F / r,    W = x F
    SV (G, c = B): U = x G',      V = -m x G / r,  W = -B G
    SH (G, c = B): U = m G / r,   V = -G',         W = 0
"""

import math

import mpmath
import numpy as np
from oracles import secant_start
from scipy import special


def _radial(m, kind, c, rr, lib):
    """(F, F', F'') at rr of Z_m (kind 0) or W_m (kind 1) of argument sqrt|c| rr."""
    s = lib["sqrt"](abs(c))
    z = s * rr
    if c > 0:
        f = lib["jv"] if kind == 0 else lib["yv"]
        F, Fm = f(m, z), f(m - 1, z)
        Fp = s * (Fm - m * F / z)
        Fpp = -(Fp / rr) - (c - m * m / (rr * rr)) * F
    else:
        if kind == 0:
            F, Fm = lib["iv"](m, z), lib["iv"](m - 1, z)
            Fp = s * (Fm - m * F / z)
        else:
            F, Fm = lib["kv"](m, z), lib["kv"](m - 1, z)
            Fp = s * (-Fm - m * F / z)
        Fpp = -(Fp / rr) - (c - m * m / (rr * rr)) * F
    return F, Fp, Fpp


def _fields(field, m, x, B, F, Fp, Fpp, rr):
    """(U, U', V, V', W, W') of one field from its radial function."""
    if field == "P":
        return Fp, Fpp, -m * F / rr, -m * (Fp / rr - F / (rr * rr)), x * F, x * Fp
    if field == "SV":
        return x * Fp, x * Fpp, -m * x * F / rr, -m * x * (Fp / rr - F / (rr * rr)), -B * F, -B * Fp
    return m * F / rr, m * (Fp / rr - F / (rr * rr)), -Fp, -Fpp, 0 * F, 0 * F


def _tractions(m, x, lam, rr, U, Up, V, Vp, W, Wp):
    div = Up + (U + m * V) / rr - x * W
    return lam * div + 2 * Up, Vp - (V + m * U) / rr, x * U + Wp


_NP = {"sqrt": math.sqrt, "jv": special.jv, "yv": special.yv, "iv": special.iv, "kv": special.kv}
_MP = {"sqrt": mpmath.sqrt, "jv": mpmath.besselj, "yv": mpmath.bessely, "iv": mpmath.besseli,
       "kv": mpmath.besselk}


def gazis_matrix(m, x, w, ratio, eta, lib=_NP, mat=None):
    lam = 1 / ratio - 2
    A = ratio * w * w - x * x
    B = w * w - x * x
    cols = []
    for field, c in (("P", A), ("SV", B), ("SH", B)):
        for kind in (0, 1):
            col = []
            for rr in (eta, 1):
                F, Fp, Fpp = _radial(m, kind, c, rr, lib)
                col += list(_tractions(m, x, lam, rr, *_fields(field, m, x, B, F, Fp, Fpp, rr)))
            cols.append(col)
    return cols


def gazis_det(m, x, w, ratio, eta):
    """Double-precision determinant, each column scaled to unit maximum."""
    M = np.array(gazis_matrix(m, x, w, ratio, eta), dtype=float)
    M /= np.max(np.abs(M), axis=1, keepdims=True)
    return float(np.linalg.det(M))


def mp_gazis_det(m, x, w, ratio, eta, dps=40):
    """The same determinant in mpmath at ``dps`` digits (unscaled)."""
    with mpmath.workdps(dps):
        x, w, ratio, eta = (mpmath.mpf(v) for v in (x, w, ratio, eta))
        return mpmath.det(mpmath.matrix(gazis_matrix(m, x, w, ratio, eta, _MP)))


def mp_root_near(m, x0, w, ratio, eta, dps=40):
    """The oracle's root in x at fixed w nearest x0 (mpmath secant), as a float."""
    with mpmath.workdps(dps):
        return float(mpmath.findroot(lambda x: mp_gazis_det(m, x, w, ratio, eta, dps), secant_start(x0),
                                     tol=mpmath.mpf(10) ** (-2 * dps // 3)))


def mp_root_near_w(m, x, w0, ratio, eta, dps=40):
    """The oracle's root in w at fixed x nearest w0."""
    with mpmath.workdps(dps):
        return float(mpmath.findroot(lambda w: mp_gazis_det(m, x, w, ratio, eta, dps), secant_start(w0),
                                     tol=mpmath.mpf(10) ** (-2 * dps // 3)))


def scan_roots(m, w, ratio, eta, x_max, points=6000):
    """Every real x in (0, x_max) with D = 0 at fixed w: sign changes of the double scan
    in each open interval between the lines A = 0, B = 0, refined by bisection."""
    from pipe_oracle import scan_between_lines

    return scan_between_lines(lambda x: gazis_det(m, x, w, ratio, eta), w, ratio, x_max, points)


def mp_k0_factors(m, w, ratio, eta, dps=30):
    """(axial shear, plane strain) factors of the determinant at k = 0, in mpmath: the
    2x2 of sigma_rz of SV(J), SV(Y) and the 4x4 of (sigma_rr, sigma_rtheta) of P(J),
    P(Y), SH(J), SH(Y) at r = eta and 1 (x = 0 decouples them)."""
    with mpmath.workdps(dps):
        cols = gazis_matrix(m, mpmath.mpf(0), mpmath.mpf(w), mpmath.mpf(ratio), mpmath.mpf(eta), _MP)
        shear = mpmath.matrix([[cols[j][i] for j in (2, 3)] for i in (2, 5)])
        plane = mpmath.matrix([[cols[j][i] for j in (0, 1, 4, 5)] for i in (0, 1, 3, 4)])
        return mpmath.det(shear), mpmath.det(plane)
