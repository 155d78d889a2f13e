"""F(1,1) of the solid rod near the origin, from its 3x3 with the factor w^2 divided out.

In the F(m,n) matrix of :mod:`pochhammer._flexural` (m = 1), the first column (the P
field, functions of A = r w^2 - x^2) equals -x times the second plus the third (the SV and
SH fields, functions of B = w^2 - x^2) when w = 0, for every x: at w = 0 the P and SV
fields of a bending rod are one rigid motion. The determinant therefore carries the
factor w^2 = u exactly, and computed as it stands it loses that factor's digits to
cancellation: about 4 log10(1/x) near F(1,1), where w ~ x^2 (the reason F(1,1) below
k a ~ 0.35 was solved in mpmath). Replacing the first column by col1 + x col2 - col3 (which
leaves the determinant unchanged) makes it u times a column v whose entries need
g_m(A) - g_m(B) only through divided differences,

    (g_m(A) - g_m(B)) / (A - B) = -1/2 integral_0^1 g_{m+1}(B + t (A - B)) dt,

computed by Gauss-Legendre quadrature without cancellation. What remains,
D~ = det[v, col2, col3] = D / w^2, has the same roots for w > 0. Its rounding bound on
F(1,1) (nu = 0.3, relative in w): 4e-15 at k a = 0.35, 6e-14 at 0.11, 6e-12 at 0.011,
against 7e-14, 5e-12 and 7e-8 for the plain 3x3; checked against the separately written
flexural oracle of the tests.

The g_m(z) = J_m(s)/s^m (z = s^2; I_m for z < 0) are their Taylor series, unscaled, valid
for the small |z| of this region (|z| <= Z_MAX).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._flexural import cofactors3

__all__ = ["Z_MAX", "f11_det", "f11_noise"]

#: Largest |A|, |B| for which the Taylor series of g_m are used here (their terms fall as
#: (|z|/4)^k / (k! (m+k)!); at 16 the sum converges to double precision in 30 terms).
Z_MAX = 16.0
#: Gauss-Legendre points on [0, 1] for the divided differences: the integrand is entire
#: and varies by |A - B| / 4 ~ w^2 / 4 over the interval, so 8 points are exact to
#: rounding wherever this module is used.
_T, _WQ = np.polynomial.legendre.leggauss(8)
_T = 0.5 * (_T + 1.0)
_WQ = 0.5 * _WQ


@numba.njit(cache=True)
def _g(z, m):
    """g_m(z) = J_m(s) / s^m at z = s^2 (the modified I_m for z < 0): Taylor series."""
    term = 1.0
    for j in range(1, m + 1):
        term /= 2.0 * j
    total = term
    for k in range(1, 80):
        term *= -0.25 * z / (k * (m + k))
        total += term
        if abs(term) <= 1e-17 * abs(total):
            break
    return total


@numba.njit(cache=True)
def _core(x, w, r, g1A, g2A, g3A, g1B, g2B, g3B, g4B, d1, d2, d1X, d2X, d1u, d2u):
    """D~ and its partials (D~, D~_x, D~_w) from the g values at A and B and the divided
    differences d_m = (g_m(A) - g_m(B)) / (A - B) with their partials in X = x^2 and
    u = w^2 (module notes)."""
    X = x * x
    u = w * w
    B = u - X
    rm1 = r - 1.0
    # partials of the g's in X and u (dg_m/dz = -g_{m+1}/2; A_X = B_X = -1, A_u = r, B_u = 1)
    g1A_X, g1A_u = 0.5 * g2A, -0.5 * r * g2A
    g2A_X, g2A_u = 0.5 * g3A, -0.5 * r * g3A
    g1B_X, g1B_u = 0.5 * g2B, -0.5 * g2B
    g2B_X, g2B_u = 0.5 * g3B, -0.5 * g3B
    g3B_X, g3B_u = 0.5 * g4B, -0.5 * g4B
    # the new first column v = (col1 + x col2 - col3) / u; entries and their X, u partials
    v1 = 2.0 * X * rm1 * (d1 - d2) - g1A + 2.0 * r * g2A + 2.0 * g2B
    v1X = (2.0 * rm1 * (d1 - d2) + 2.0 * X * rm1 * (d1X - d2X) - g1A_X + 2.0 * r * g2A_X
           + 2.0 * g2B_X)
    v1u = 2.0 * X * rm1 * (d1u - d2u) - g1A_u + 2.0 * r * g2A_u + 2.0 * g2B_u
    v2 = -2.0 * X * rm1 * d2 + 2.0 * r * g2A + 2.0 * g2B - g1B
    v2X = -2.0 * rm1 * d2 - 2.0 * X * rm1 * d2X + 2.0 * r * g2A_X + 2.0 * g2B_X - g1B_X
    v2u = -2.0 * X * rm1 * d2u + 2.0 * r * g2A_u + 2.0 * g2B_u - g1B_u
    q = 2.0 * rm1 * d1 + 2.0 * X * rm1 * d2 - 2.0 * r * g2A + g2B
    qX = 2.0 * rm1 * d1X + 2.0 * rm1 * d2 + 2.0 * X * rm1 * d2X - 2.0 * r * g2A_X + g2B_X
    qu = 2.0 * rm1 * d1u + 2.0 * X * rm1 * d2u - 2.0 * r * g2A_u + g2B_u
    v3, v3xe, v3X, v3u = x * q, q, x * qX, x * qu
    # the SV and SH columns of _flexural.combine_flexural at m = 1
    e12 = x * (B * g3B - g1B)
    e12xe = B * g3B - g1B
    e12X = x * (-g3B + B * g3B_X - g1B_X)
    e12u = x * (g3B + B * g3B_u - g1B_u)
    e22 = x * B * g3B
    e22xe = B * g3B
    e22X = x * (-g3B + B * g3B_X)
    e22u = x * (g3B + B * g3B_u)
    e32 = -(g1B + (X - B) * g2B)
    e32X = -(g1B_X + 2.0 * g2B + (X - B) * g2B_X)
    e32u = -(g1B_u - g2B + (X - B) * g2B_u)
    e13 = -2.0 * B * g2B
    e13X = 2.0 * g2B - 2.0 * B * g2B_X
    e13u = -2.0 * g2B - 2.0 * B * g2B_u
    e23 = -2.0 * B * g2B + B * g1B
    e23X = 2.0 * g2B - 2.0 * B * g2B_X - g1B + B * g1B_X
    e23u = -2.0 * g2B - 2.0 * B * g2B_u + g1B + B * g1B_u
    e33 = x * g1B
    e33xe = g1B
    e33X = x * g1B_X
    e33u = x * g1B_u
    c11, c12, c13, c21, c22, c23, c31, c32, c33 = cofactors3(v1, e12, e13, v2, e22, e23, v3, e32, e33)
    D = v1 * c11 + e12 * c12 + e13 * c13
    # Jacobi's formula, d/dx = (explicit x) + 2 x d/dX, d/dw = 2 w d/du
    Dxe = c31 * v3xe + c12 * e12xe + c22 * e22xe + c33 * e33xe
    DX = (c11 * v1X + c21 * v2X + c31 * v3X + c12 * e12X + c22 * e22X + c32 * e32X
          + c13 * e13X + c23 * e23X + c33 * e33X)
    Du = (c11 * v1u + c21 * v2u + c31 * v3u + c12 * e12u + c22 * e22u + c32 * e32u
          + c13 * e13u + c23 * e23u + c33 * e33u)
    return D, Dxe + 2.0 * x * DX, 2.0 * w * Du


@numba.njit(cache=True)
def _inputs(x, w, r, T, WQ):
    """The g values at A and B and the divided differences with their partials."""
    X = x * x
    u = w * w
    A = r * u - X
    B = u - X
    delta = A - B
    d1 = d2 = d1X = d2X = d1u = d2u = 0.0
    for i in range(T.shape[0]):
        t, wt = T[i], WQ[i]
        z = B + t * delta
        g2, g3, g4 = _g(z, 2), _g(z, 3), _g(z, 4)
        dz_u = (1.0 - t) + t * r
        d1 += -0.5 * wt * g2
        d2 += -0.5 * wt * g3
        d1X += -0.25 * wt * g3
        d2X += -0.25 * wt * g4
        d1u += 0.25 * wt * g3 * dz_u
        d2u += 0.25 * wt * g4 * dz_u
    return (_g(A, 1), _g(A, 2), _g(A, 3), _g(B, 1), _g(B, 2), _g(B, 3), _g(B, 4),
            d1, d2, d1X, d2X, d1u, d2u)


@numba.njit(cache=True)
def _det(x, w, r, T, WQ):
    g1A, g2A, g3A, g1B, g2B, g3B, g4B, d1, d2, d1X, d2X, d1u, d2u = _inputs(x, w, r, T, WQ)
    return _core(x, w, r, g1A, g2A, g3A, g1B, g2B, g3B, g4B, d1, d2, d1X, d2X, d1u, d2u)


@numba.njit(cache=True)
def _noise(x, w, r, T, WQ, signs):
    """Largest change of D~ when every input value is rounded by one unit (2.2e-16, the
    sign patterns given), over |w D~_w|: the relative resolution of the root in w."""
    vals = _inputs(x, w, r, T, WQ)
    D, _, Dw = _core(x, w, r, *vals)
    arr = np.empty(13)
    for i in range(13):
        arr[i] = vals[i]
    worst = 0.0
    for p in range(signs.shape[0]):
        v = arr * (1.0 + 2.2e-16 * signs[p])
        Dp, _, _ = _core(x, w, r, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10],
                         v[11], v[12])
        worst = max(worst, abs(Dp - D))
    return worst / abs(w * Dw) if Dw != 0.0 else math.inf


_SIGNS = np.random.default_rng(12345).choice([-1.0, 1.0], size=(8, 13))


def f11_det(x: float, w: float, r: float) -> tuple:
    """(D~, D~_x, D~_w) = the solid rod's F(1,n) determinant over w^2 and its partials,
    at x = k a, w = omega a / c_s (|A|, |B| <= Z_MAX); its roots for w > 0 are F(1,n)'s."""
    return _det(float(x), float(w), float(r), _T, _WQ)


def f11_noise(x: float, w: float, r: float) -> float:
    """Relative resolution in w of a root of :func:`f11_det` at (x, w) (see :func:`_noise`)."""
    return float(_noise(float(x), float(w), float(r), _T, _WQ, _SIGNS))
