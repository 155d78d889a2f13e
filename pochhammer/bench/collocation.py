"""A Chebyshev-collocation eigen solver for the guided modes of a rod or pipe.

The method GEWtool and other spectral-collocation (SAFE-like) codes use, written here
apart from the tracer (it shares no code with it): the Navier equations in displacement
form, for the ansatz u_r = U cos m theta, u_theta = V sin m theta, u_z = i W cos m theta
(units: radius b, shear modulus 1, x = k b, w = omega b / c_s, l = lambda / mu),

    U'' + U'/r - (m^2+1) U/r^2 - 2m V/r^2 - x^2 U + (l+1) Delta' + w^2 U = 0
    V'' + V'/r - (m^2+1) V/r^2 - 2m U/r^2 - x^2 V - (l+1)(m/r) Delta + w^2 V = 0
    W'' + W'/r - m^2 W/r^2 - x^2 W + (l+1) x Delta + w^2 W = 0,   Delta = U' + (U + mV)/r - x W

with traction-free rows l Delta + 2U' = V' - (V + mU)/r = x U + W' = 0 on each free
surface, are collocated on Chebyshev points. A solid rod uses the folded diameter
[-1, 1] with the parities of the regular solution (U, V ~ (-1)^(m+1), W ~ (-1)^m under
r -> -r; L. N. Trefethen, Spectral Methods in MATLAB, SIAM 2000, ch. 11), a pipe the
interval [eta, 1]. At fixed x the frequencies are a generalized eigenproblem in w^2; at
fixed w the wavenumbers a quadratic one in x, solved by companion linearization. It
misses no mode (every eigenvalue of the discretised operator comes out) and its
accuracy grows spectrally with the number of points.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

__all__ = ["cheb", "operators", "frequencies", "wavenumbers"]


def cheb(n: int):
    """Chebyshev points t_j = cos(pi j / (n-1)) and the differentiation matrix (Trefethen)."""
    t = np.cos(np.pi * np.arange(n) / (n - 1))
    c = np.ones(n)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(n)
    X = t[:, None] - t[None, :]
    D = np.outer(c, 1.0 / c) / (X + np.eye(n))
    D -= np.diag(D.sum(axis=1))
    return t, D


def operators(m: int, ratio: float, n: int, *, eta: float = 0.0, family: str = "flexural"):
    """(A0, A1, A2, M) with A(x) = A0 + x A1 + x^2 A2 and A(x) q + w^2 M q = 0.

    ``family``: "longitudinal" (m = 0, unknowns U, W), "torsional" (m = 0, V) or
    "flexural" (U, V, W). ``n`` Chebyshev points on the diameter (solid, even) or on
    [eta, 1] (pipe).
    """
    lam = 1.0 / ratio - 2.0
    t, D = cheb(n)
    D2 = D @ D
    if eta == 0.0:
        if n % 2:
            raise ValueError(f"n={n} must be even for a solid rod (no point on the axis)")
        h = n // 2
        pos = np.arange(h)
        mir = n - 1 - pos
        r = t[:h]

        def fold(Mx, p):
            return Mx[np.ix_(pos, pos)] + p * Mx[np.ix_(pos, mir)]

        pu = (-1.0) ** (m + 1)
        pw = (-1.0) ** m
        Du, D2u, Dw, D2w = fold(D, pu), fold(D2, pu), fold(D, pw), fold(D2, pw)
        bnd = [0]
    else:
        r = eta + (1.0 - eta) * (t + 1.0) / 2.0
        s = 2.0 / (1.0 - eta)
        Du, D2u = s * D, s * s * D2
        Dw, D2w = Du, D2u
        bnd = [0, n - 1]
    k = r.size
    I = np.eye(k)
    Z = np.zeros((k, k))
    R1 = np.diag(1.0 / r)
    R2 = np.diag(1.0 / r ** 2)
    Dv, D2v = Du, D2u
    # rows (R, Theta, Z) x columns (U, V, W), split by power of x
    a0 = [[D2u + R1 @ Du - (m * m + 1) * R2 + (lam + 1) * (D2u + R1 @ Du - R2),
           -2 * m * R2 + (lam + 1) * (m * R1 @ Dv - m * R2), Z],
          [-2 * m * R2 - (lam + 1) * m * R1 @ (Du + R1),
           D2v + R1 @ Dv - (m * m + 1) * R2 - (lam + 1) * m * m * R2, Z],
          [Z, Z, D2w + R1 @ Dw - m * m * R2]]
    a1 = [[Z, Z, -(lam + 1) * Dw],
          [Z, Z, (lam + 1) * m * R1],
          [(lam + 1) * (Du + R1), (lam + 1) * m * R1, Z]]
    a2 = [[-I, Z, Z], [Z, -I, Z], [Z, Z, -I - (lam + 1) * I]]
    # traction rows at each free surface replace the equations there
    t0 = [[lam * (Du + R1) + 2 * Du, lam * m * R1, Z],
          [-m * R1, Dv - R1, Z],
          [Z, Z, Dw]]
    t1 = [[Z, Z, -lam * I], [Z, Z, Z], [I, Z, Z]]
    mass = [[I, Z, Z], [Z, I, Z], [Z, Z, I]]
    zero = [[Z] * 3 for _ in range(3)]
    blocks = [a0, a1, a2, mass]
    for i in range(3):
        for j in range(3):
            for b, rows in zip(blocks, (t0, t1, zero, zero)):
                b[i][j] = b[i][j].copy()
                b[i][j][bnd, :] = rows[i][j][bnd, :]
    keep = {"longitudinal": [0, 2], "torsional": [1], "flexural": [0, 1, 2]}[family]
    if family != "flexural" and m != 0:
        raise ValueError(f"family={family!r} needs m = 0 (got {m})")
    return tuple(np.block([[b[i][j] for j in keep] for i in keep]) for b in blocks)


#: An eigenvalue w^2 of :func:`frequencies` down to -ZERO_EIG_TOL times the largest one
#: is a zero (the rigid motions at k = 0) rounded below it: the pencil is semi-definite, so
#: it has no negative w^2, and its rounding is eps times the spectrum's scale (a thin
#: wall's T(0,1) at k = 0 came out as -2e-8 at eta 0.95, -3e-7 at 0.99).
ZERO_EIG_TOL = 1e-12


def frequencies(m, ratio, x, w_max, n, *, eta=0.0, family="flexural", imag_tol=1e-6):
    """Every w in [0, w_max] at fixed real x (ascending): the finite real eigenvalues."""
    A0, A1, A2, M = operators(m, ratio, n, eta=eta, family=family)
    A = A0 + x * A1 + x * x * A2
    ev = linalg.eigvals(-A, M)
    ev = ev[np.isfinite(ev)]
    ev = ev[np.abs(ev.imag) <= imag_tol * np.maximum(1.0, np.abs(ev.real))].real
    ev = ev[ev >= -ZERO_EIG_TOL * max(1.0, float(np.abs(ev).max(initial=0.0)))]
    w = np.sqrt(np.maximum(ev, 0.0))
    return np.sort(w[w <= w_max])


def wavenumbers(m, ratio, w, n, *, eta=0.0, family="flexural", imag_tol=1e-8, x_max=None):
    """Every real x > 0 at fixed w (ascending): the quadratic eigenproblem
    (A0 + w^2 M) + x A1 + x^2 A2, linearized to twice the size."""
    A0, A1, A2, M = operators(m, ratio, n, eta=eta, family=family)
    k = A0.shape[0]
    I = np.eye(k)
    Z = np.zeros((k, k))
    L = np.block([[Z, I], [-(A0 + w * w * M), -A1]])
    R = np.block([[I, Z], [Z, A2]])
    ev = linalg.eigvals(L, R)
    ev = ev[np.isfinite(ev)]
    ev = ev[(np.abs(ev.imag) <= imag_tol * np.maximum(1.0, np.abs(ev.real))) & (ev.real > 1e-9)].real
    if x_max is not None:
        ev = ev[ev <= x_max]
    return np.sort(ev)
