"""A thin pipe's F(m,n): the frequency equation from the wall's transfer matrix.

Across a thin wall Gazis's 6x6 (Bessel fields at both surfaces) loses the digits the
tracer needs: its rows at the two surfaces nearly coincide, and at low frequency every
field tends to one rigid motion, so its determinant is the small difference of large
terms (a relative root noise of 0.7 for F(2,1) at eta = 0.97). The wall's state-space
form has no such cancellation. With the fields

    u_r = U(r) cos(m theta),  u_theta = V(r) sin(m theta),  u_z = i W(r) cos(m theta),
    sigma_rr = R cos,  sigma_rtheta = S sin,  sigma_rz = i T cos  (times e^{i(kz - omega t)}),

Hooke's law and the equations of motion give y' = M(r) y for y = (U, V, W, R, S, T), real
and entire in k and omega (the first-order form of the Navier equations in r, as in the
transfer-matrix method of Thomson 1950 and Haskell 1953, here for cylindrical harmonics).
The propagator Phi(b, a) carries y across the wall; with both surfaces free,
y(a) = (u_a, 0) and the tractions at b are Phi_tu u_a, so the frequency equation is

    D = det Phi_tu(b, a; k, omega) = 0        (3x3, no spurious factor).

Phi is entire and invertible, so every zero of D is a mode and every mode a zero; D is
even in k (k -> -k with W, T -> -W, -T is a similarity with determinant +1) and in
omega. Phi, dPhi/dk and dPhi/domega are integrated together from r = a to b by
Gragg-Bulirsch-Stoer extrapolation (modified midpoint steps, Richardson in h^2) over
steps of at most THIN_STEP (dimensionless rate times length). The growth of Phi is
exp(k (b - a)), so the form serves thin walls (THIN_WALL_ETA): where k (b - a) is large
its rounding grows as exp(2 k (b - a)), which the resolution estimate reports.

Dimensionless: radius r in outer radii, x = k b, w = omega b / c_s, mu = 1, rho = 1,
lambda + 2 mu = 1/q with q = (c_s/c_p)^2 (the tracer's ``r``).

References: W. T. Thomson, J. Appl. Phys. 21, 89 (1950); N. A. Haskell, Bull. Seismol.
Soc. Am. 43, 17 (1953); D. C. Gazis, J. Acoust. Soc. Am. 31, 568 (1959).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["THIN_WALL_ETA", "THIN_STEP", "thin_table", "thin_det", "thin_root_noise",
           "thin_w_noise", "thin_propagator", "propagate_span", "thin_fields"]

#: A pipe's F(m,n) is traced with this form from this radius ratio up (at eta = 0.95
#: both forms resolve every root of the oracle grid; beyond it Gazis's 6x6 cannot).
THIN_WALL_ETA = 0.95
#: Largest step across the wall, as (step length) x (fastest rate of the fields:
#: max(k, omega/c_s, m/r, 1)). With EXTRAPOLATION_LEVELS levels the truncation error is
#: 1e-16 of the largest entry of Phi at 0.5, but D cancels: on the plate-like F(2,1) at
#: eta 0.99, k b = 47, steps of 0.5 left 7e-13 of x D_x in D (the root off by that much,
#: and sent to mpmath); at 0.25, 1e-15, the rounding.
THIN_STEP = 0.25
#: Levels of the Bulirsch-Stoer extrapolation (modified midpoint with 2, 4, ..., 2L
#: substeps): order 2L in the step.
EXTRAPOLATION_LEVELS = 6
#: The resolution of a root (thin_root_noise): SPREAD_SAFETY times the spread of D over
#: SPREAD_VARIANTS other step counts. Against the oracle's mpmath roots the spread alone
#: is 1 to 7 times the actual error; a first-order rounding bound (the absolute operator
#: across the wall times the extrapolation's rounding gain, 271 for six levels) was 60 to
#: 700 times, and sent a tenth of a thin wall's roots to mpmath (about 1 s each at
#: k b = 40) for nothing.
SPREAD_VARIANTS = 3
SPREAD_SAFETY = 4.0
#: Rounding of the final 3x3 (common to every variant, so not in the spread): this many
#: eps times the sum of |P_ij C_ij| (entries times cofactors).
DET_ULPS = 4.0


def thin_table(eta: float, order: int) -> np.ndarray:
    """The kernel's table for this form: (eta, m) in a (1, 1, 1, 2) array (every kernel
    takes a 4-D table)."""
    return np.array([eta, float(order)], dtype=float).reshape(1, 1, 1, 2)


@numba.njit(cache=True)
def _rhs(s, Y, out, x, w, q, m, nc):
    """out = dY/dr of the columns of Y (6 x nc) at radius s; nc = 18 also adds, to
    columns 6..11 and 12..17, the k- and omega-derivatives of the operator applied to
    columns 0..5 (the sensitivity equations of Phi_x and Phi_w)."""
    L = 1.0 / q
    lam = L - 2.0
    inv = 1.0 / s
    w2 = w * w
    for c in range(nc):
        U, V, W, R, S, T = Y[0, c], Y[1, c], Y[2, c], Y[3, c], Y[4, c], Y[5, c]
        e = (U + m * V) * inv - x * W  # epsilon_thetatheta + epsilon_zz
        D = (R + 2.0 * e) / L  # the dilatation
        Stt = lam * D + 2.0 * (U + m * V) * inv
        Szz = lam * D - 2.0 * x * W
        out[0, c] = (R - lam * e) / L
        out[1, c] = S + (V + m * U) * inv
        out[2, c] = T - x * U
        out[3, c] = -w2 * U - m * S * inv + x * T - (R - Stt) * inv
        out[4, c] = -w2 * V + m * Stt * inv + x * (x * V - m * W * inv) - 2.0 * S * inv
        out[5, c] = -w2 * W - m * inv * (x * V - m * W * inv) - x * Szz - T * inv
    if nc < 18:  # no sensitivity columns
        return
    for c in range(6):  # after the loop above, which also sets columns 6..17
        U, V, W, R, T = Y[0, c], Y[1, c], Y[2, c], Y[3, c], Y[5, c]
        e = (U + m * V) * inv - x * W
        Szz = lam * (R + 2.0 * e) / L - 2.0 * x * W
        Dx = -2.0 * W / L  # d(dilatation)/dx
        Sttx = lam * Dx
        Szzx = lam * Dx - 2.0 * W
        k = 6 + c
        out[0, k] += lam * W / L
        out[2, k] -= U
        out[3, k] += T + Sttx * inv
        out[4, k] += m * Sttx * inv + 2.0 * x * V - m * W * inv
        out[5, k] += -m * inv * V - Szz - x * Szzx
        j = 12 + c
        out[3, j] -= 2.0 * w * U
        out[4, j] -= 2.0 * w * V
        out[5, j] -= 2.0 * w * W


@numba.njit(cache=True)
def _steps(eta, x, w, m, r1=1.0):
    """Steps of at most THIN_STEP rate-lengths from eta to r1."""
    rate = max(1.0, abs(x), abs(w), m / eta)
    return max(1, int(math.ceil((r1 - eta) * rate / THIN_STEP)))


@numba.njit(cache=True)
def thin_propagator(eta, x, w, q, m, nc):
    """Phi(1, eta) (6 x 6; with nc = 18 also dPhi/dx and dPhi/dw beside it)."""
    return _propagate(eta, x, w, q, m, nc, _steps(eta, x, w, m))


@numba.njit(cache=True)
def _propagate(eta, x, w, q, m, nc, nbig):
    """thin_propagator over ``nbig`` equal steps."""
    return propagate_span(eta, 1.0, x, w, q, m, nc, nbig)


@numba.njit(cache=True)
def propagate_span(r0, r1, x, w, q, m, nc, nbig):
    """Phi(r1, r0) (6 x 6; with nc = 18 also its x- and w-derivatives) over ``nbig``
    equal steps."""
    eta = r0
    Y = np.zeros((6, nc))
    for i in range(6):
        Y[i, i] = 1.0
    H = (r1 - r0) / nbig
    nl = EXTRAPOLATION_LEVELS
    tab = np.empty((nl, nl, 6, nc))
    z0 = np.empty((6, nc))
    z1 = np.empty((6, nc))
    fz = np.empty((6, nc))
    # element loops, not array expressions: the same arithmetic, and each expression had
    # cost its own compiled kernel (about 6 s of the first pipe F(m,n) call's compiling)
    for big in range(nbig):
        s0 = eta + big * H
        for j in range(nl):
            n = 2 * (j + 1)
            h = H / n
            for a in range(6):
                for c in range(nc):
                    z0[a, c] = Y[a, c]
            _rhs(s0, z0, fz, x, w, q, m, nc)
            for a in range(6):
                for c in range(nc):
                    z1[a, c] = z0[a, c] + h * fz[a, c]
            for k in range(1, n):
                _rhs(s0 + k * h, z1, fz, x, w, q, m, nc)
                for a in range(6):
                    for c in range(nc):
                        z2 = z0[a, c] + 2.0 * h * fz[a, c]
                        z0[a, c] = z1[a, c]
                        z1[a, c] = z2
            _rhs(s0 + H, z1, fz, x, w, q, m, nc)
            for a in range(6):
                for c in range(nc):
                    tab[j, 0, a, c] = 0.5 * (z1[a, c] + z0[a, c] + h * fz[a, c])
            for i in range(1, j + 1):
                ratio = ((j + 1.0) / (j + 1.0 - i)) ** 2
                for a in range(6):
                    for c in range(nc):
                        tab[j, i, a, c] = (tab[j, i - 1, a, c]
                                           + (tab[j, i - 1, a, c] - tab[j - 1, i - 1, a, c]) / (ratio - 1.0))
        for a in range(6):
            for c in range(nc):
                Y[a, c] = tab[nl - 1, nl - 1, a, c]
    return Y


@numba.njit(cache=True)
def _cofactors(P):
    """Cofactor matrix of a 3x3."""
    C = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            i1, i2 = (i + 1) % 3, (i + 2) % 3
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            C[i, j] = P[i1, j1] * P[i2, j2] - P[i1, j2] * P[i2, j1]
    return C


@numba.njit(cache=True)
def _det3(P):
    return (P[0, 0] * (P[1, 1] * P[2, 2] - P[1, 2] * P[2, 1])
            - P[0, 1] * (P[1, 0] * P[2, 2] - P[1, 2] * P[2, 0])
            + P[0, 2] * (P[1, 0] * P[2, 1] - P[1, 1] * P[2, 0]))


@numba.njit(cache=True)
def thin_det(x, w, q, tab):
    """(D, D_x, D_w) of D = det Phi_tu at one point; ``tab`` from :func:`thin_table`."""
    eta = tab[0, 0, 0, 0]
    m = tab[0, 0, 0, 1]
    Y = thin_propagator(eta, x, w, q, m, np.int64(18))  # int64, not Literal[int]: one compiled version
    P = Y[3:6, 0:3]
    C = _cofactors(P)
    Dx = 0.0
    Dw = 0.0
    for i in range(3):  # Jacobi's formula: dD = sum_ij C_ij dP_ij
        for j in range(3):
            Dx += C[i, j] * Y[3 + i, 6 + j]
            Dw += C[i, j] * Y[3 + i, 12 + j]
    return _det3(P), Dx, Dw


@numba.njit(cache=True)
def _noise(x, w, q, tab):
    """(noise of D, D_x, D_w): SPREAD_SAFETY times the largest change of D when the wall
    is crossed in 1 to SPREAD_VARIANTS more steps (each a different sequence of
    roundings and truncations); at least the rounding bound of the final 3x3 (DET_ULPS).
    Not |D| itself: the residual of a root is the Newton iteration's to judge, and a root
    converged to 3e-13 would otherwise count as unresolved and go to mpmath."""
    eta = tab[0, 0, 0, 0]
    m = tab[0, 0, 0, 1]
    D, Dx, Dw = thin_det(x, w, q, tab)
    n = _steps(eta, x, w, m)
    spread = 0.0
    P = np.empty((3, 3))
    for k in range(1, SPREAD_VARIANTS + 1):
        Y = _propagate(eta, x, w, q, m, np.int64(6), n + k)
        P[:, :] = Y[3:6, 0:3]
        spread = max(spread, abs(_det3(P) - D))
    C = _cofactors(P)
    perm = 0.0
    for i in range(3):
        for j in range(3):
            perm += abs(P[i, j] * C[i, j])
    return max(SPREAD_SAFETY * spread, DET_ULPS * 2.0 ** -52 * perm), Dx, Dw


@numba.njit(cache=True)
def _relative_noise(x, w, q, tab, in_w):
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        nz, Dx, Dw = _noise(x[i], w[i], q, tab)
        den = abs(w[i] * Dw) if in_w else abs(x[i] * Dx)
        out[i] = nz / den if den > 0.0 else math.inf
    return out


def thin_root_noise(x, w, q, tab):
    """Relative resolution in x at fixed w of roots (x, w) (arrays): the noise of D
    over |x D_x|."""
    return _relative_noise(x, w, q, tab, False)


def thin_w_noise(x, w, q, tab):
    """Relative resolution in w at fixed x of roots (x, w) (arrays): the noise of D
    over |w D_w|."""
    return _relative_noise(x, w, q, tab, True)


def thin_fields(m: int, x: float, w: float, q: float, eta: float, r) -> list:
    """A thin pipe's F(m,n) profile at the root (x, w) from the wall's state, in the form
    of :func:`pochhammer._pipe_shapes._fields`: [U, V, W, U', V', W', (U + m V)/r,
    (V + m U)/r, m W / r] over the radii r (eta <= r <= 1, any order). The state at the
    inner surface is (u_a, 0): u_a the null vector (SVD) of Phi_tu(1, eta); it is carried
    to each radius by the propagator, and the derivatives are the first three rows of
    M(r) y. Free of the cancellation that costs Gazis's fields digits across a thin wall
    (the same reason the tracer uses this form there)."""
    r = np.asarray(r, dtype=float)
    Y = thin_propagator(eta, x, w, q, float(m), 6)
    _, _, vt = np.linalg.svd(Y[3:6, 0:3])
    y = np.concatenate([vt[-1], np.zeros(3)])
    order = np.argsort(r, kind="stable")
    out = np.empty((6, r.size))
    dy = np.empty((6, r.size))
    at = eta
    one = np.empty((6, 1))
    for k in order:
        rk = float(r[k])
        if rk > at:
            y = propagate_span(at, rk, x, w, q, float(m), 6, _steps(at, x, w, float(m), rk)) @ y
            at = rk
        out[:, k] = y
        one[:, 0] = y
        _rhs(rk, one.copy(), one, x, w, q, float(m), 1)
        dy[:, k] = one[:, 0]
    U, V, W = out[0], out[1], out[2]
    return [U, V, W, dy[0], dy[1], dy[2], (U + m * V) / r, (V + m * U) / r, m * W / r]
