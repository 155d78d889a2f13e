"""The flexural frequency equation F(m,n), m >= 1, of a solid rod in a real, entire form.

Dimensionless variables as for L(0,n): ``x = k a``, ``w = omega a / c_s``,
``r = (c_s/c_p)^2``, ``A = r w^2 - x^2``, ``B = w^2 - x^2``. With the entire functions

    g_n(z) = J_n(s) / s^n  (z = s^2 >= 0),   I_n(s) / s^n  (z = -s^2 < 0),   g_n(0) = 1 / (2^n n!)

the displacement potentials P (dilatational), SV and SH (shear) of circumferential order
m (Pochhammer 1876; Pao & Mindlin 1960; Onoe 1955) give the traction matrix at r = a.
Printed in its usual (P, SV, SH) form the determinant has a simple zero on the whole
line B = 0 (phase speed c_s): there the SV field equals x times the SH field. The column
(SV - x SH) / B removes it; the matrix here is

    [[(x^2 - B) g_A + 2m(m-1) g_A + 2A g_A+,  x (B g_B++ - g_B),   2m((m-1) g_B - B g_B+)          ],
     [-2m((m-1) g_A - A g_A+),                x B g_B++,           -2m(m-1) g_B - 2B g_B+ + B g_B   ],
     [2x (m g_A - A g_A+),                    -(m g_B + (x^2 - B) g_B+),  m x g_B                  ]]

with g_c = g_m(c), g_c+ = g_{m+1}(c), g_c++ = g_{m+2}(c). It is written with the
recurrence ``z g_{n+2}(z) = 2(n+1) g_{n+1}(z) - g_n(z)`` so that no entry is a difference
of nearly equal terms as A, B -> 0 (the long-wave limit of F(1,1)). Its determinant is
real for real (x, w), even in x, and vanishes at k = 0 only on the factors

    axial shear   J_m'(w) = 0                      (entry (3, 2))
    plane strain  M11 M23 - M13 M21 = 0 at x = 0   (in-plane vibrations of the disc).

Column 1 holds functions of A only, columns 2 and 3 of B only, so the exponentially
scaled Bessel set (``exp(-s)`` for the modified functions) scales D by a positive factor.
Derivatives use ``g_n'(z) = -g_{n+1}(z) / 2``.

References
----------
L. Pochhammer, J. reine angew. Math. 81 (1876) 324-336.
Y.-H. Pao and R. D. Mindlin, J. Appl. Mech. 27 (1960) 513-520.
M. Onoe, Rep. Inst. Ind. Sci. Univ. Tokyo 5 (1955).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numba.extending import register_jitable
from scipy import special

__all__ = ["combine_flexural", "combine_flexural_ab", "flexural_entries", "cofactors3", "g_set_numpy",
           "plane_strain_factor",
           "cutoffs_flexural"]


@register_jitable
def cofactors3(e11, e12, e13, e21, e22, e23, e31, e32, e33):
    """The nine cofactors (c11, c12, ..., c33) of the 3x3 [[e11, e12, e13], [e21, ...], ...].
    Plain arithmetic, so it serves Numba (registered), NumPy and mpmath alike."""
    return (e22 * e33 - e23 * e32, -(e21 * e33 - e23 * e31), e21 * e32 - e22 * e31,
            -(e12 * e33 - e13 * e32), e11 * e33 - e13 * e31, -(e11 * e32 - e12 * e31),
            e12 * e23 - e13 * e22, -(e11 * e23 - e13 * e21), e11 * e22 - e12 * e21)


@register_jitable
def flexural_entries(x, w, r, m, ga0, ga1, gb0, gb1, gb2):
    """The nine entries (e11, e12, e13, e21, ..., e33) of the F(m,n) matrix (module
    notes) from the g set at A (``ga*``) and B (``gb*``). Plain arithmetic."""
    X = x * x
    A = r * w * w - X
    B = w * w - X
    mm = m * (m - 1.0)
    return ((X - B) * ga0 + 2.0 * mm * ga0 + 2.0 * A * ga1,
            x * (B * gb2 - gb0),
            2.0 * m * ((m - 1.0) * gb0 - B * gb1),
            -2.0 * m * ((m - 1.0) * ga0 - A * ga1),
            x * B * gb2,
            -2.0 * mm * gb0 - 2.0 * B * gb1 + B * gb0,
            2.0 * x * (m * ga0 - A * ga1),
            -(m * gb0 + (X - B) * gb1),
            m * x * gb0)


def combine_flexural(x, w, r, m, ga0, ga1, ga2, gb0, gb1, gb2):
    """Determinant ``D`` of the F(m,n) matrix and its partials ``D_x``, ``D_w``.

    ``ga*`` are g_m, g_{m+1}, g_{m+2} at A, ``gb*`` at B (scaled alike per argument).
    Plain arithmetic only, so one formula serves Numba, NumPy and mpmath.
    """
    D, Dx_ab, D_A, D_B = combine_flexural_ab(x, w, r, m, ga0, ga1, ga2, gb0, gb1, gb2)
    return D, Dx_ab - 2.0 * x * (D_A + D_B), 2.0 * w * (r * D_A + D_B)


@register_jitable
def combine_flexural_ab(x, w, r, m, ga0, ga1, ga2, gb0, gb1, gb2):
    """(D, D_x at fixed A and B, D_A, D_B) of :func:`combine_flexural` (A and B taken
    as independent: what a rounding of A or B changes D by)."""
    X = x * x
    A = r * w * w - X
    B = w * w - X
    dga0 = -0.5 * ga1
    dga1 = -0.5 * ga2
    dgb0 = -0.5 * gb1
    dgb1 = -0.5 * gb2
    mm = m * (m - 1.0)
    e11, e12, e13, e21, e22, e23, e31, e32, e33 = flexural_entries(x, w, r, m, ga0, ga1, gb0, gb1, gb2)
    # partials of the entries at fixed (A, B): ex (d/dx), ea (d/dA), eb (d/dB)
    e11x = 2.0 * x * ga0
    e11a = (X - B) * dga0 + 2.0 * mm * dga0 + 2.0 * ga1 + 2.0 * A * dga1
    e11b = -ga0
    e21a = -2.0 * m * ((m - 1.0) * dga0 - ga1 - A * dga1)
    e31x = 2.0 * (m * ga0 - A * ga1)
    e31a = 2.0 * x * (m * dga0 - ga1 - A * dga1)
    # x (B g_{m+2} - g_m) = x (2(m+1) g_{m+1} - 2 g_m): its B-derivative from the latter
    e12x = B * gb2 - gb0
    e12b = x * (2.0 * (m + 1.0) * dgb1 - 2.0 * dgb0)
    e22x = B * gb2
    e22b = x * (2.0 * (m + 1.0) * dgb1 - dgb0)
    e32x = -2.0 * x * gb1
    e32b = -(m * dgb0 - gb1 + (X - B) * dgb1)
    e13b = 2.0 * m * ((m - 1.0) * dgb0 - gb1 - B * dgb1)
    e23b = -2.0 * mm * dgb0 - 2.0 * gb1 - 2.0 * B * dgb1 + gb0 + B * dgb0
    e33x = m * gb0
    e33b = m * x * dgb0
    c11, c12, c13, c21, c22, c23, c31, c32, c33 = cofactors3(e11, e12, e13, e21, e22, e23, e31, e32, e33)
    D = e11 * c11 + e12 * c12 + e13 * c13
    # Jacobi's formula: dD = sum cof_ij de_ij, each de = ex dx + ea dA + eb dB
    Dx_ab = c11 * e11x + c31 * e31x + c12 * e12x + c22 * e22x + c32 * e32x + c33 * e33x
    D_A = c11 * e11a + c21 * e21a + c31 * e31a
    D_B = (c11 * e11b + c12 * e12b + c22 * e22b + c32 * e32b + c13 * e13b + c23 * e23b
           + c33 * e33b)
    return D, Dx_ab, D_A, D_B


#: Below this Bessel argument s the g_n come from their Taylor series (8 terms: the
#: truncation error is below 1e-30 relative there).
SERIES_S = 0.05


def g_set_numpy(z, m: int):
    """``(g_m, g_{m+1}, g_{m+2}, s_mod)`` at real ``z`` (any shape), exponentially scaled.

    ``s_mod`` is the exponent removed: ``sqrt(-z)`` where ``z < 0``, else 0.
    """
    z = np.asarray(z, dtype=float)
    s = np.sqrt(np.abs(z))
    neg = z < 0
    small = s < SERIES_S
    ss = np.where(small, 1.0, s)  # placeholder where the series is used
    sc = np.exp(-np.where(neg, s, 0.0))
    out = []
    for n in (m, m + 1, m + 2):
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            direct = np.where(neg, special.ive(n, ss), special.jv(n, ss)) / ss ** n
        term = np.full(z.shape, 1.0 / (2.0 ** n * math.factorial(n)))
        series = term.copy()
        for k in range(1, 8):
            term = term * (-z / 4.0) / (k * (n + k))
            series = series + term
        out.append(np.where(small, series * sc, direct))
    return out[0], out[1], out[2], np.where(neg, s, 0.0)


def plane_strain_factor(w, r: float, m: int):
    """The k = 0 plane-strain factor M11 M23 - M13 M21 at w = omega a / c_s (array)."""
    w = np.asarray(w, dtype=float)
    A = r * w * w
    B = w * w
    ga0, ga1, _, _ = g_set_numpy(A, m)
    gb0, gb1, _, _ = g_set_numpy(B, m)
    mm = m * (m - 1.0)
    e11 = -B * ga0 + 2.0 * mm * ga0 + 2.0 * A * ga1
    e21 = -2.0 * m * ((m - 1.0) * ga0 - A * ga1)
    e13 = 2.0 * m * ((m - 1.0) * gb0 - B * gb1)
    e23 = -2.0 * mm * gb0 - 2.0 * B * gb1 + B * gb0
    return e11 * e23 - e13 * e21


#: Grid step in w of the sign-change scan of the plane-strain factor. Its roots are
#: at least ~0.3 apart for every nu tested (-0.99 to 0.499, m <= 12); a pair closer than
#: a cell is still found by the extremum test in :func:`cutoffs_flexural`.
CUTOFF_SCAN_STEP = 0.01


def cutoffs_flexural(r: float, m: int, w_limit: float):
    """Exact cutoffs w = omega a / c_s of F(m,n) up to ``w_limit``, with their factor.

    Returns ``(w, factor)``: ascending cutoffs and, for each, "axial shear" (J_m'(w) = 0)
    or "plane strain". The origin (F(1,1), a rigid translation at w = 0) is not listed.
    Computed once per (r, m) up to the next power of two of ``w_limit`` (read-only arrays).
    """
    limit = 2.0 ** math.ceil(math.log2(max(float(w_limit), 8.0)))
    w, factor = _cutoffs_flexural(float(r), int(m), limit)
    keep = w <= w_limit
    return w[keep], factor[keep]


@functools.lru_cache(maxsize=128)
def _cutoffs_flexural(r: float, m: int, w_limit: float):
    from scipy.optimize import brentq, minimize_scalar

    n = int(w_limit / math.pi) + 3
    shear = special.jnp_zeros(m, n)
    shear = shear[shear <= w_limit]
    grid = np.arange(CUTOFF_SCAN_STEP, w_limit + CUTOFF_SCAN_STEP, CUTOFF_SCAN_STEP)

    def f(v):
        return float(plane_strain_factor(v, r, m))

    vals = plane_strain_factor(grid, r, m)
    roots = []
    sg = np.sign(vals)
    for i in np.flatnonzero(sg[:-1] * sg[1:] < 0):
        roots.append(brentq(f, grid[i], grid[i + 1], xtol=1e-15, rtol=8.9e-16))
    # a pair of roots inside one cell leaves no sign change but a local extremum of f
    # towards zero: locate it, and if f changes sign there split the cell
    a = np.abs(vals)
    for i in np.flatnonzero((a[1:-1] < a[:-2]) & (a[1:-1] < a[2:]) & (sg[:-2] == sg[1:-1])
                            & (sg[1:-1] == sg[2:])) + 1:
        s0 = sg[i]
        res = minimize_scalar(lambda v: s0 * f(v), bounds=(grid[i - 1], grid[i + 1]),
                              method="bounded", options={"xatol": 1e-14})
        if np.sign(f(res.x)) != s0:
            roots.append(brentq(f, grid[i - 1], res.x, xtol=1e-15, rtol=8.9e-16))
            roots.append(brentq(f, res.x, grid[i + 1], xtol=1e-15, rtol=8.9e-16))
    roots = np.asarray([v for v in roots if v <= w_limit])
    w = np.concatenate([shear, roots])
    factor = np.array(["axial shear"] * shear.size + ["plane strain"] * roots.size, dtype=object)
    order = np.argsort(w, kind="stable")
    w, factor = w[order], factor[order]
    w.flags.writeable = False
    factor.flags.writeable = False
    return w, factor


def mp_g_set(ctx, z, m: int):
    """(g_m, g_{m+1}, g_{m+2}) at z in the mpmath context ``ctx`` (unscaled), from one
    power series (:func:`pochhammer._mp_bessel.g_set`)."""
    from ._mp_bessel import g_set

    return g_set(ctx, m, z)
