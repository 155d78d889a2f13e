"""F(1,1) of a pipe near the origin, from Gazis's 6x6 with the factor w^4 divided out.

In the F(m,n) matrix of :mod:`pochhammer._pipe_flexural` (columns P(Pe), P(Qe) of
A = r w^2 - x^2; the divided SV columns [SV -+ x SH](Pe, Qe) / B and SH(Pe), SH(Qe) of
B = w^2 - x^2), at w = 0 (A = B = -x^2, one function for both fields) the P and SV fields
of each radial function are one rigid motion, and for every x and every rho

    P(F) - eps SH(F) + x [SV(F) - eps x SH(F)] / B = 0        (eps = +1 for Pe, -1 for Qe),

as substituting F' = eps m F / rho + c sigma into the traction rows shows term by term
(the identities k = -(m + 1), m - 1 of the divided columns are what make the sigma terms
cancel). Replacing each P column by that combination, which leaves the determinant as it
is, makes it w^2 times a column whose entries need F(A) - F(B) only as divided
differences, so D = w^4 D~ exactly; computed as it stands, D loses those factors' digits
to cancellation (the plain 6x6 resolves F(1,1) of a steel pipe of radius ratio 0.5 only
to 2e-5 at k b = 0.1 and 1e-12 at 1.2). With delta = w^2, Delta F = (F(A) - F(B)) / delta
= (r - 1) F[A, B], the new column's rows at rho are

    e1 = (2 X + k1 / rho^2) Delta F + 2 X Delta sigma / rho - F_A - (2 r sigma_A + 2 eps m sigma_B) / rho
    e2 = k2 Delta F / rho^2 + (2 m X Delta sigma - 2 m r sigma_A - 2 eps sigma_B) / rho - eps F_B
    e3 = 2 x eps m Delta F / rho - 2 x X Delta sigma + x (2 r sigma_A - sigma_B)

(X = x^2, k1 = 2 m^2 - 2 eps m, k2 = 2 m - 2 eps m^2). D~ = D / w^4 has the same roots for
w > 0 and no factor of w left.

The radial data (F, sigma of Pe and Qe at rho = a and 1) are the power series in c of
:func:`pochhammer._pipe_flexural._polynomials` in double precision, by Horner's rule;
the divided differences come from the same recurrence run on two arguments,
d_j = A d_{j+1} + V_{j+1}(B) (V the Horner partial sums at B), which has no subtraction:
on F(1,1) (phase speed below c_s) A < B < 0, where the terms of Pe's series and of its
divided differences all have one sign.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np

from ._pipe_flexural import (VALUE_ULPS, _div_column, _field_column, _polynomials, _radial_entire,
                             laplace6_compiled)

__all__ = ["Z_MAX_PIPE", "pipe_f11_det", "pipe_f11_noise"]

#: Largest |A|, |B| at which the power series are summed here (the tracer's central
#: piece, PIECE_WIDTH^2; F(1,1)'s unresolved stretch ends well inside it, c ~ -1.5 at
#: radius ratio 0.5).
Z_MAX_PIPE = 4.0
#: Terms kept of each series: at |c| = Z_MAX_PIPE the first dropped term is below 1e-40
#: of the sum (checked when the coefficients are made).
N_TERMS = 40


@functools.lru_cache(maxsize=64)
def _coefficients(eta: float) -> np.ndarray:
    """(8, N_TERMS): the series of F, sigma of Pe at a, at 1, of Qe at a, at 1 (m = 1),
    rows in the order of the table's slots."""
    rows = []
    for fc, sc in _polynomials(float(eta), 1):
        rows += [[float(v) for v in fc], [float(v) for v in sc]]
    full = np.array([row + [0.0] * (max(map(len, rows)) - len(row)) for row in rows])
    kept = full[:, :N_TERMS]
    powers = Z_MAX_PIPE ** np.arange(full.shape[1])
    tail = np.abs(full[:, N_TERMS:] * powers[N_TERMS:]).max()
    if not tail <= 1e-40 * np.abs(kept * powers[:N_TERMS]).sum(axis=1).min():
        raise RuntimeError(f"N_TERMS={N_TERMS} terms do not reach |c| = Z_MAX_PIPE at eta = {eta}")
    return np.ascontiguousarray(kept)


@numba.njit(cache=True)
def _series(coefs, A, B):
    """Per row: p(A), p'(A), p(B), p'(B), p[A, B] and its partials in A and in B."""
    out = np.empty((coefs.shape[0], 7))
    for i in range(coefs.shape[0]):
        vA = dA = vB = dvB = d = ddA = ddB = 0.0
        for j in range(coefs.shape[1] - 1, -1, -1):
            c = coefs[i, j]
            ddA = d + A * ddA
            ddB = A * ddB + dvB
            d = A * d + vB
            dvB = vB + B * dvB
            vB = B * vB + c
            dA = vA + A * dA
            vA = A * vA + c
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = vA, dA, vB, dvB
        out[i, 4], out[i, 5], out[i, 6] = d, ddA, ddB
    return out


@numba.njit(cache=True)
def _entry(coef, coef_x, R, Rx, Rw):
    """(e, e_x, e_w) of the entry sum_q coef_q R_q (coefficients depend on x only)."""
    e = ex = ew = 0.0
    for q in range(coef.shape[0]):
        e += coef[q] * R[q]
        ex += coef_x[q] * R[q] + coef[q] * Rx[q]
        ew += coef[q] * Rw[q]
    return e, ex, ew


@numba.njit(cache=True)
def _quotient_column(x, w, r, m, a, S, j, eps):
    """The combined P column over w^2 of the radial function in rows j..j+3 of S (Pe:
    j = 0, eps = +1; Qe: j = 4, eps = -1): entries, x- and w-partials."""
    X = x * x
    Ax, Aw, Bx, Bw = -2.0 * x, 2.0 * r * w, -2.0 * x, 2.0 * w
    k1 = 2.0 * m * m - 2.0 * eps * m
    k2 = 2.0 * m - 2.0 * eps * m * m
    E = np.empty(6)
    EX = np.empty(6)
    EW = np.empty(6)
    R = np.empty(6)
    Rx = np.empty(6)
    Rw = np.empty(6)
    cf = np.empty(6)
    cfx = np.empty(6)
    for side in range(2):
        rho = a if side == 0 else 1.0
        f, s = S[j + 2 * side], S[j + 2 * side + 1]  # F's and sigma's series values
        # R = (Delta F, Delta sigma, F_A, sigma_A, F_B, sigma_B)
        R[0], R[1] = (r - 1.0) * f[4], (r - 1.0) * s[4]
        Rx[0], Rx[1] = (r - 1.0) * (f[5] * Ax + f[6] * Bx), (r - 1.0) * (s[5] * Ax + s[6] * Bx)
        Rw[0], Rw[1] = (r - 1.0) * (f[5] * Aw + f[6] * Bw), (r - 1.0) * (s[5] * Aw + s[6] * Bw)
        R[2], R[3], R[4], R[5] = f[0], s[0], f[2], s[2]
        Rx[2], Rx[3], Rx[4], Rx[5] = f[1] * Ax, s[1] * Ax, f[3] * Bx, s[3] * Bx
        Rw[2], Rw[3], Rw[4], Rw[5] = f[1] * Aw, s[1] * Aw, f[3] * Bw, s[3] * Bw
        # e1
        cf[0], cf[1], cf[2], cf[3], cf[4], cf[5] = (2.0 * X + k1 / (rho * rho), 2.0 * X / rho, -1.0,
                                                    -2.0 * r / rho, 0.0, -2.0 * eps * m / rho)
        cfx[0], cfx[1], cfx[2], cfx[3], cfx[4], cfx[5] = 4.0 * x, 4.0 * x / rho, 0.0, 0.0, 0.0, 0.0
        E[3 * side], EX[3 * side], EW[3 * side] = _entry(cf, cfx, R, Rx, Rw)
        # e2
        cf[0], cf[1], cf[2], cf[3], cf[4], cf[5] = (k2 / (rho * rho), 2.0 * m * X / rho, 0.0,
                                                    -2.0 * m * r / rho, -eps, -2.0 * eps / rho)
        cfx[0], cfx[1], cfx[2], cfx[3], cfx[4], cfx[5] = 0.0, 4.0 * m * x / rho, 0.0, 0.0, 0.0, 0.0
        E[3 * side + 1], EX[3 * side + 1], EW[3 * side + 1] = _entry(cf, cfx, R, Rx, Rw)
        # e3
        cf[0], cf[1], cf[2], cf[3], cf[4], cf[5] = (2.0 * x * eps * m / rho, -2.0 * x * X, 0.0,
                                                    2.0 * x * r, 0.0, -x)
        cfx[0], cfx[1], cfx[2], cfx[3], cfx[4], cfx[5] = 2.0 * eps * m / rho, -6.0 * X, 0.0, 2.0 * r, 0.0, -1.0
        E[3 * side + 2], EX[3 * side + 2], EW[3 * side + 2] = _entry(cf, cfx, R, Rx, Rw)
    return ((E[0], E[1], E[2], E[3], E[4], E[5]), (EX[0], EX[1], EX[2], EX[3], EX[4], EX[5]),
            (EW[0], EW[1], EW[2], EW[3], EW[4], EW[5]))


@numba.njit(cache=True)
def _columns(x, w, r, a, S):
    """The six columns of D~ (entries, x- and w-partials) from the series values S."""
    m = 1.0
    X = x * x
    B = w * w - X
    XB = X - B
    cx, cwB = -2.0 * x, 2.0 * w
    vB = (S[0, 2], S[1, 2], S[2, 2], S[3, 2], S[4, 2], S[5, 2], S[6, 2], S[7, 2],
          S[0, 3], S[1, 3], S[2, 3], S[3, 3], S[4, 3], S[5, 3], S[6, 3], S[7, 3])
    c0 = _quotient_column(x, w, r, m, a, S, np.int64(0), 1.0)  # int64: one compiled version
    c1 = _quotient_column(x, w, r, m, a, S, np.int64(4), -1.0)
    dxb = -2.0 * w  # d(x^2 - B)/dw
    c2 = _div_column(x, dxb, XB, m, a, vB, 0, 1.0, cx, cwB)
    c3 = _div_column(x, dxb, XB, m, a, vB, 4, -1.0, cx, cwB)
    c4 = _field_column(2, x, dxb, XB, B, m, a, _radial_entire(m, a, B, vB, 0, 1.0), cx, cwB)
    c5 = _field_column(2, x, dxb, XB, B, m, a, _radial_entire(m, a, B, vB, 4, -1.0), cx, cwB)
    return (c0, c1, c2, c3, c4, c5)


@numba.njit(cache=True)
def _det(x, w, r, a, coefs):
    X = x * x
    S = _series(coefs, r * w * w - X, w * w - X)
    return laplace6_compiled(_columns(x, w, r, a, S), 0.0)


@numba.njit(cache=True)
def _noise(x, w, r, a, coefs, signs, in_w):
    """Relative resolution of a root of D~ at (x, w), in x (or, ``in_w``, in w): the
    larger of (i) the change of D~ when every series value is rounded by one unit
    (2.2e-16, the sign patterns given) and (ii) VALUE_ULPS units of every entry in
    laplace6_compiled's first-order bound (the rule of the plain 6x6), over |x D~_x| (|w D~_w|)."""
    X = x * x
    S = _series(coefs, r * w * w - X, w * w - X)
    cols = _columns(x, w, r, a, S)
    D, Dx, Dw = laplace6_compiled(cols, 0.0)
    worst = VALUE_ULPS * 2.220446049250313e-16 * laplace6_compiled(cols, 1.0)[2]
    for p in range(signs.shape[0]):
        Sp = S * (1.0 + 2.220446049250313e-16 * signs[p])
        worst = max(worst, abs(laplace6_compiled(_columns(x, w, r, a, Sp), 0.0)[0] - D))
    den = abs(w * Dw) if in_w else abs(x * Dx)
    return worst / den if den > 0.0 else math.inf


_SIGNS = np.random.default_rng(2026).choice([-1.0, 1.0], size=(8, 8, 7))


def pipe_f11_det(x: float, w: float, r: float, eta: float) -> tuple:
    """(D~, D~_x, D~_w): a pipe's F(1,n) determinant over w^4 and its partials at
    x = k b, w = omega b / c_s (b the outer radius, radius ratio ``eta``; |A|, |B| <=
    Z_MAX_PIPE); its roots for w > 0 are F(1,n)'s."""
    return _det(float(x), float(w), float(r), float(eta), _coefficients(float(eta)))


def pipe_f11_noise(x: float, w: float, r: float, eta: float, in_w: bool = False) -> float:
    """Relative resolution in x (``in_w``: in w) of a root of :func:`pipe_f11_det` at
    (x, w) (see :func:`_noise`)."""
    return float(_noise(float(x), float(w), float(r), float(eta), _coefficients(float(eta)), _SIGNS,
                        bool(in_w)))
