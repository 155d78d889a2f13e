"""The Pochhammer-Chree frequency equation for L(0,n) in a real, entire, scaled form.

Dimensionless variables: ``x = k a`` and ``w = omega a / c_s``; the only material
number is ``r = (c_s/c_p)^2``. With ``A = (alpha a)^2 = r w^2 - x^2`` and
``B = (beta a)^2 = w^2 - x^2``, the Pochhammer-Chree frequency equation for L(0,n)
(Pochhammer 1876, Chree 1889; in the form of Knak et al. 2022, Eq. 1) multiplied by
``a^4`` reads

    q [ 2A(B + x^2) f1(A) f1(B) - (B - x^2)^2 f0(A) f1(B) - 4 x^2 A f1(A) f0(B) ]

with the entire functions of ``z = s^2``

    f0(z) = J0(s),   f1(z) = J1(s)/s,   f2(z) = J2(s)/s^2      (z >= 0)
    f0(z) = I0(s),   f1(z) = I1(s)/s,   f2(z) = I2(s)/s^2      (z = -s^2 < 0).

The factor ``q = beta a`` is the spurious root at phase speed c_s and is dropped.
The bracket is real for real (x, w) and has no root at phase speed c_p either. Each
term holds one function of A and one of B, so multiplying by ``exp(-s_A - s_B)``
(``s`` the modified-Bessel argument, 0 in the oscillatory regime) scales all terms
alike: the exponentially scaled Bessel functions keep it finite at any ``w``.
Derivatives use ``f0' = -f1/2`` and ``f1' = -f2/2`` (d/dz).

References
----------
L. Pochhammer, J. reine angew. Math. 81 (1876) 324-336.
C. Chree, Trans. Camb. Phil. Soc. 14 (1889) 250-369.
"""

from __future__ import annotations

import numpy as np
from numba.extending import register_jitable
from scipy import special

__all__ = ["combine", "combine_ab", "combine_nu0", "combine_nu0_ab", "term_sum", "term_sum_nu0",
           "bessel_set_numpy", "determinant", "scaled_determinant",
           "scaled_value"]


def combine(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b):
    """Scaled determinant ``D`` and its partials ``D_x``, ``D_w`` from Bessel values.

    Plain arithmetic only, so that the one formula serves floats (compiled by Numba),
    NumPy arrays and mpmath numbers alike.
    """
    D, D_X, D_A, D_B = combine_ab(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)
    return D, 2.0 * x * (D_X - D_A - D_B), 2.0 * w * (r * D_A + D_B)


@register_jitable
def combine_ab(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b):
    """(D, D_X, D_A, D_B): :func:`combine`'s D and its partials in X = x^2, A and B
    taken as independent (what a rounding of A or B changes D by, for the resolution
    bound of :func:`pochhammer._kernels.rod_root_noise`)."""
    X = x * x
    A = r * w * w - X
    B = w * w - X
    d1a = -0.5 * f2a  # d f1(A) / dA
    d0a = -0.5 * f1a  # d f0(A) / dA
    d1b = -0.5 * f2b
    d0b = -0.5 * f1b
    BmX = B - X
    BpX = B + X
    D = 2.0 * A * BpX * f1a * f1b - BmX * BmX * f0a * f1b - 4.0 * X * A * f1a * f0b
    D_A = (2.0 * BpX * f1a * f1b + 2.0 * A * BpX * d1a * f1b - BmX * BmX * d0a * f1b
           - 4.0 * X * f1a * f0b - 4.0 * X * A * d1a * f0b)
    D_B = (2.0 * A * f1a * f1b + 2.0 * A * BpX * f1a * d1b - 2.0 * BmX * f0a * f1b
           - BmX * BmX * f0a * d1b - 4.0 * X * A * f1a * d0b)
    D_X = 2.0 * A * f1a * f1b + 2.0 * BmX * f0a * f1b - 4.0 * A * f1a * f0b
    return D, D_X, D_A, D_B


def combine_nu0(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b):
    """The bracket for nu = 0 (r = 1/2) with its exact factor ``2A`` removed.

    For r = 1/2, ``B - x^2 = 2A``, so ``D = 2A * Dt`` with
    ``Dt = (B + x^2) f1(A) f1(B) - 2A f0(A) f1(B) - 2x^2 f1(A) f0(B)``. The factor
    ``A = 0`` is the line omega = c_p k: a plane P wave, exact in a rod without Poisson
    contraction. It crosses every other branch, so it is handled in closed form and only
    ``Dt`` is traced. ``r`` is accepted (and must be 1/2) so both forms share a signature.
    """
    D, D_X, D_A, D_B = combine_nu0_ab(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)
    return D, 2.0 * x * (D_X - D_A - D_B), 2.0 * w * (r * D_A + D_B)


@register_jitable
def combine_nu0_ab(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b):
    """(D, D_X, D_A, D_B) of :func:`combine_nu0`, as :func:`combine_ab`."""
    X = x * x
    A = r * w * w - X
    B = w * w - X
    d1a = -0.5 * f2a
    d0a = -0.5 * f1a
    d1b = -0.5 * f2b
    d0b = -0.5 * f1b
    BpX = B + X
    D = BpX * f1a * f1b - 2.0 * A * f0a * f1b - 2.0 * X * f1a * f0b
    D_A = BpX * d1a * f1b - 2.0 * f0a * f1b - 2.0 * A * d0a * f1b - 2.0 * X * d1a * f0b
    D_B = f1a * f1b + BpX * f1a * d1b - 2.0 * A * f0a * d1b - 2.0 * X * f1a * d0b
    D_X = f1a * f1b - 2.0 * f1a * f0b
    return D, D_X, D_A, D_B


def term_sum(x, w, r, f0a, f1a, f0b, f1b):
    """The sum of the absolute values of :func:`combine`'s three terms of D: what one
    unit of relative rounding in every factor can change D by, to first order (a
    root's resolution, :func:`pochhammer._kernels.rod_root_noise`)."""
    X = x * x
    A = r * w * w - X
    B = w * w - X
    return (abs(2.0 * A * (B + X) * f1a * f1b) + abs((B - X) * (B - X) * f0a * f1b)
            + abs(4.0 * X * A * f1a * f0b))


def term_sum_nu0(x, w, r, f0a, f1a, f0b, f1b):
    """:func:`term_sum` of :func:`combine_nu0`'s three terms."""
    X = x * x
    A = r * w * w - X
    B = w * w - X
    return abs((B + X) * f1a * f1b) + abs(2.0 * A * f0a * f1b) + abs(2.0 * X * f1a * f0b)


def bessel_set_numpy(z, *, with_f2: bool = True):
    """Return ``(f0, f1, f2, s_mod)`` for real ``z`` (any shape), exponentially scaled.

    ``s_mod`` is the exponent removed: ``sqrt(-z)`` where ``z < 0``, else 0. ``f2`` (only
    needed for derivatives, and the slowest to evaluate) is None unless ``with_f2``.
    """
    z = np.asarray(z, dtype=float)
    s = np.sqrt(np.abs(z))
    neg = z < 0
    small = s < 1e-3
    ss = np.where(small, 1.0, s)  # placeholder where the series is used
    with np.errstate(invalid="ignore", divide="ignore"):
        f0 = np.where(neg, special.i0e(s), special.j0(s))
        f1 = np.where(neg, special.i1e(ss), special.j1(ss)) / ss
        f2 = np.where(neg, special.ive(2, ss), special.jv(2, ss)) / (ss * ss) if with_f2 else None
    # Taylor series of the entire functions about z = 0 (relative error < 1e-18 here);
    # the scale factor exp(-s) is applied to them too so the set stays consistent.
    sc = np.exp(-np.where(neg, s, 0.0))
    f1 = np.where(small, (0.5 - z / 16.0 + z * z / 384.0) * sc, f1)
    if with_f2:
        f2 = np.where(small, (0.125 - z / 96.0 + z * z / 3072.0) * sc, f2)
    return f0, f1, f2, np.where(neg, s, 0.0)


def scaled_determinant(x, w, r):
    """Scaled dimensionless determinant and partials at ``x = k a``, ``w = omega a / c_s``.

    Returns ``(D, D_x, D_w, log_scale)`` where the true (unscaled) values are
    ``D * exp(log_scale)`` etc. Broadcasts over ``x`` and ``w``.
    """
    x, w = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(w, dtype=float))
    A = r * w * w - x * x
    B = w * w - x * x
    f0a, f1a, f2a, sa = bessel_set_numpy(A)
    f0b, f1b, f2b, sb = bessel_set_numpy(B)
    D, Dx, Dw = combine(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)
    return D, Dx, Dw, sa + sb


def determinant(rod, k, omega):
    """Pochhammer-Chree determinant for L(0,n), scaled and real, broadcasting.

    Parameters
    ----------
    rod : Rod
        The rod.
    k : array_like
        Axial wavenumber, rad/m (real).
    omega : array_like
        Angular frequency, rad/s (real).

    Returns
    -------
    ndarray
        The dimensionless, exponentially scaled determinant (see module notes). Its
        zeros are exactly the L(0,n) dispersion relation; it has no zero at phase
        speed c_s or c_p, and it stays finite for every real input.
    """
    a = rod.radius
    return scaled_value(np.asarray(k, dtype=float) * a, np.asarray(omega, dtype=float) * a / rod.c_s,
                        rod.speed_ratio_squared)


def scaled_value(x, w, r):
    """The scaled dimensionless determinant alone (no partials, so no J2/I2 needed)."""
    x, w = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(w, dtype=float))
    X = x * x
    A = r * w * w - X
    B = w * w - X
    f0a, f1a, _, _ = bessel_set_numpy(A, with_f2=False)
    f0b, f1b, _, _ = bessel_set_numpy(B, with_f2=False)
    return 2.0 * A * (B + X) * f1a * f1b - (B - X) ** 2 * f0a * f1b - 4.0 * X * A * f1a * f0b
