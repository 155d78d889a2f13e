"""F(m,n), m >= 1, of a pipe: Gazis's 6x6 frequency equation in a real form without its
spurious factor, smooth across the lines of phase speed c_p and c_s.

Dimensionless variables of the pipe (outer radius b = 1, inner radius a = eta):
``x = k b``, ``w = omega b / c_s``, ``r = (c_s/c_p)^2``, ``A = r w^2 - x^2``,
``B = w^2 - x^2``. Three potential fields of circumferential order m (Gazis 1959), each on
a solution F of ``F'' + F'/rho + (c - m^2/rho^2) F = 0`` (c = A for the dilatational P,
c = B for the shear SV and SH fields), give displacements (u_r, u_theta, u_z/i) =

    P(F):  (F',  -m F/rho,  x F)      SV(G): (x G', -m x G/rho, -B G)      SH(G): (m G/rho, -G', 0)

and their tractions (sigma_rr, sigma_rtheta, sigma_rz/i) / mu on a surface rho = const:

    P :  [(x^2 - B) F - 2F'/rho + 2m^2 F/rho^2,  -2m (F'/rho - F/rho^2),  2x F']
    SV:  [2x (-G'/rho + m^2 G/rho^2 - B G),       -2m x (G'/rho - G/rho^2), (x^2 - B) G']
    SH:  [2m (G'/rho - G/rho^2),                   2G'/rho - 2m^2 G/rho^2 + B G,  m x G/rho]

The frequency equation is the 6x6 determinant of the three tractions at rho = a and 1 of
two independent solutions of each field.

The basis near c = 0 (|c| <= PIECE_WIDTH^2). The classical pair (J_m, Y_m) changes form
at c = 0 (to I_m, K_m) and carries a logarithm; the pair used there is entire in c:

    Pe(rho; c) = (rho/a)^m g_m(c rho^2) / g_m(0)                   (g_m(z) = J_m(sqrt z)/sqrt(z)^m)
    Qe(rho; c) = the second solution with Y_m's term ln(s/2) J_m removed (its other terms
                 are entire in c), normalised to Qe(rho; 0) = (rho/a)^-m,

both summed from their power series in mpmath. Unlike the fundamental pair at r = a, this
pair does not mix the growing rho^m and the decaying rho^-m solutions, so a thick wall at
high order m (the two differ by (1/a)^(2m) across the wall) costs no digits. At B = 0 the
SV field of rho^(+-m) equals +-x times its SH field, so the plain determinant has a double
zero B^2 on the whole line c_phase = c_s (Gazis's hidden factor, invisible to a sign scan
but flattening Newton there). The columns [SV(Pe) - x SH(Pe)] / B and
[SV(Qe) + x SH(Qe)] / B remove it; they need only sigma(rho) = (F' -+ m F/rho) / c, which
is entire and also summed from the series, so no column is a difference of nearly equal
numbers:

    [SV(F) -+ x SH(F)] / B = [2x (k sigma/rho - F),  +-x (2k sigma/rho - F),  (x^2 - B) sigma -+ m F/rho]

with k = -(m + 1) for Pe (upper signs) and k = m - 1 for Qe (lower signs).

Beyond the central piece the fields use the exponentially scaled pairs J_m(s rho) / M_m(s),
Y_m(s rho) / M_m(s a) (M_m = sqrt(J_m^2 + Y_m^2), Nicholson's modulus, never zero) for
c = s^2 > 0 and I_m(t rho) / I_m(t), K_m(t rho) / K_m(t a) for c = -t^2 < 0: every entry
stays bounded and the columns SV, SH need no division there. The changes of basis only
scale D: for a pair of the P field by the sign of its Wronskian ratio (-1 for (J, Y),
+1 for (I, K)), for the shear field by a square (the same change in SV and SH) over B^2;
the kernel multiplies by those signs, so D keeps its sign across every switch and its
roots and D / D_w are the same on both sides.

References
----------
D. C. Gazis, J. Acoust. Soc. Am. 31 (1959) 568-578 and 579-584.
NIST Digital Library of Mathematical Functions, 10.8.1 (the series of Y_m), 10.18
(Nicholson's modulus M_m, decreasing in its argument).
"""

from __future__ import annotations

import functools
import math
import threading

import numba
import numpy as np
from numba.extending import register_jitable

from ._bessel_table import PIECE_WIDTH, clenshaw8, table_frame
from ._mp_bessel import ik_n1_n, jy_n1_n
from ._pipe_longitudinal import _det4, _perm4

__all__ = ["pipe_f_table", "pipe_f_det", "combine_pipe_f", "combine_pipe_f_ab", "f_columns_along",
           "mp_pipe_f_determinant", "pipe_f_cutoffs", "pipe_f_root_noise", "pipe_f_noise_terms", "pipe_f_w_noise"]

#: Slots of the table: 8 functions and their c-derivatives, then the header (eta, m).
_HEADER = 16
#: mpmath digits of the central piece's series.
TABLE_DPS = 40
#: Most terms of the central piece's power series (|c rho^2 / 4| <= 1 there; each
#: evaluation stops at the first k with (|c|/4)^k / (k!)^2 below 10^-(dps + 5), which for
#: up to 150 digits is before this).
SERIES_TERMS = 80


# --------------------------------------------------------------------------------------
# The entire pair (Pe, Qe) from its power series (mpmath).

def _series_terms(ctx, m: int, a):
    """Terms (coef, e, p, log) of Pe and Qe: each is coef c^e rho^p (ln rho)^log."""
    pe = []
    mf = ctx.factorial(m)
    for k in range(SERIES_TERMS):
        pe.append((mf * (-ctx.mpf(1) / 4) ** k / (ctx.factorial(k) * ctx.factorial(m + k)) / a ** m,
                   k, m + 2 * k, 0))
    # Y_m's series (DLMF 10.8.1) times s^m, with (2/pi) ln(s/2) s^m J_m(s rho) removed,
    # then scaled by -pi a^m / ((m-1)! 2^m) so that Qe(rho; 0) = (rho/a)^-m
    scale = -ctx.pi * a ** m / (ctx.factorial(m - 1) * ctx.mpf(2) ** m)
    qe = []
    for k in range(m):
        qe.append((scale * (-1 / ctx.pi) * ctx.mpf(2) ** m * ctx.factorial(m - k - 1)
                   / (ctx.factorial(k) * ctx.mpf(4) ** k), k, 2 * k - m, 0))
    for k in range(SERIES_TERMS):
        base = (-ctx.mpf(1) / 4) ** k / (ctx.factorial(k) * ctx.factorial(m + k) * ctx.mpf(2) ** m)
        qe.append((scale * (2 / ctx.pi) * base, m + k, m + 2 * k, 1))
        psi = ctx.digamma(k + 1) + ctx.digamma(m + k + 1)
        qe.append((scale * (-1 / ctx.pi) * psi * base, m + k, m + 2 * k, 0))
    return pe, qe


#: Digits of the series' polynomial coefficients (computed once per (eta, m)): above any
#: precision the tracer asks mpmath for.
COEF_DPS = 160


@functools.lru_cache(maxsize=64)
def _polynomials(eta: float, m: int):
    """Coefficients in c of (F, sigma) of Pe and Qe at rho = a and 1, at COEF_DPS digits:
    ((Pe at a), (Pe at 1), (Qe at a), (Qe at 1)), each (F coefficients, sigma coefficients),
    with sigma = (F' -+ m F / rho) / c."""
    import mpmath

    ctx = mpmath.MPContext()
    ctx.dps = COEF_DPS
    a = ctx.mpf(eta)
    pe, qe = _series_terms(ctx, m, a)
    degree = SERIES_TERMS + m + 1
    out = []
    for terms, eps_m in ((pe, m), (qe, -m)):
        for rho in (a, ctx.mpf(1)):
            lr = ctx.log(rho)
            fc = [ctx.mpf(0)] * (degree + 1)
            sc = [ctx.mpf(0)] * (degree + 1)
            for coef, e, p, lg in terms:
                L = lr if lg else 1
                fc[e] += coef * rho ** p * L
                # F' -+ m F / rho of this term: coef c^e rho^(p-1) ((p - eps_m) L + lg); zero
                # only for the c^0 terms, which are exact solutions at c = 0
                br = coef * rho ** (p - 1) * ((p - eps_m) * L + lg)
                if br != 0:
                    sc[e - 1] += br
            out.append((tuple(fc), tuple(sc)))
    return tuple(out)


def _horner(ctx, coefs, c, n):
    """(p(c), p'(c)) of the polynomial with the first n + 1 coefficients."""
    v = ctx.mpf(0)
    d = ctx.mpf(0)
    for j in range(n, -1, -1):
        d = d * c + v
        v = v * c + coefs[j]
    return v, d


def _terms_needed(ctx, c):
    """Last series index k that can matter at c (see SERIES_TERMS)."""
    q = abs(float(c)) / 4.0
    if q == 0.0:
        return 1
    limit = -(ctx.dps + 5) * math.log(10.0)
    k, lt = 0, 0.0
    while k < SERIES_TERMS - 1:
        k += 1
        lt += math.log(q) - 2.0 * math.log(k)
        if lt < limit:
            break
    return k


def _entire_mp(ctx, c, a, m):
    """The 16 central values (Pe, sigma_P at a; at 1; Qe, sigma_Q at a; at 1; then their
    c-derivatives) at c, in mpmath."""
    polys = _polynomials(float(a), int(m))
    n = min(_terms_needed(ctx, c) + int(m) + 1, SERIES_TERMS + int(m) + 1)
    vals, ders = [], []
    for fc, sc in polys:
        F, dF = _horner(ctx, fc, c, n)
        sg, dsg = _horner(ctx, sc, c, n)
        vals += [F, sg]
        ders += [dF, dsg]
    return tuple(vals + ders)


# --------------------------------------------------------------------------------------
# The scaled Bessel pairs beyond the central piece (SciPy for the table, mpmath for the
# polish).

def _j_growth(s, m):
    """(s^2 / (s^2 + m^2))^m: J_m(s rho) / M_m(s)'s growth as s^(2m) for s << m (M_m
    Nicholson's modulus), tending to 1 beyond s = m."""
    return (s * s / (s * s + m * m)) ** m


def _scaled_scipy(c_sign, s, a, m):
    """(Z(a), Z'(a), Z(1), Z'(1), W(a), W'(a), W(1), W'(1)): the scaled pair at s > 0."""
    from scipy import special as sp

    out = []
    if c_sign > 0:
        mod_b = np.hypot(sp.jv(m, s), sp.yv(m, s))
        mod_a = np.hypot(sp.jv(m, s * a), sp.yv(m, s * a))
        # J_m(s rho) / M_m(s) grows as s^(2m) below s = m: across a piece up to (4/2)^(2m)
        # (1e6 for m = 10), and a Chebyshev fit is good to eps of its largest value (roots
        # were off by up to 3e-11 where a field fell on the low end). Over _j_growth it is
        # flat; a positive factor common to the function's slots (one column's) moves
        # neither roots nor slopes.
        for f, scale in ((sp.jv, mod_b * _j_growth(s, m)), (sp.yv, mod_a)):
            for rho in (a, 1.0):
                z = s * rho
                F = f(m, z)
                out += [F / scale, s * (f(m - 1, z) - m * F / z) / scale]
        return out
    for rho in (a, 1.0):  # I_m(t rho) / I_m(t) = ive(t rho) / ive(t) e^{-t (1 - rho)}
        z = s * rho
        e = np.exp(-s * (1.0 - rho))
        den = sp.ive(m, s)
        out += [sp.ive(m, z) / den * e, s * (sp.ive(m - 1, z) - m * sp.ive(m, z) / z) / den * e]
    for rho in (a, 1.0):  # K_m(t rho) / K_m(t a) = kve(t rho) / kve(t a) e^{-t (rho - a)}
        z = s * rho
        e = np.exp(-s * (rho - a))
        den = sp.kve(m, s * a)
        out += [sp.kve(m, z) / den * e, s * (-sp.kve(m - 1, z) - m * sp.kve(m, z) / z) / den * e]
    return out


def _scaled_mp(ctx, c, a, m):
    """The unscaled pair (J_m, Y_m) or (I_m, K_m) at a and 1 with c-derivatives, mpmath:
    the same 16 slots as the table's outer pieces (a positive scale apart)."""
    s = ctx.sqrt(abs(c))
    pos = c > 0
    pairs = jy_n1_n if pos else ik_n1_n
    g = 1 / (2 * s) if pos else -1 / (2 * s)  # d/dc = (d/ds) / (dc/ds)
    m = int(m)
    # both orders of both functions at each radius from one pair of series
    at = []
    for rho in (a, ctx.mpf(1)):
        below, now = pairs(ctx, m, s * rho)
        at.append((rho, s * rho, now, below))
    vals, ders = [], []
    for j, sgn in ((0, 1), (1, -1)):  # (J, Y) or (I, K)
        for rho, z, now, below in at:
            F = now[j]
            if pos:
                dF = below[j] - m * F / z
                ddF = -dF / z - (1 - m * m / (z * z)) * F
            else:
                dF = (below[j] if sgn > 0 else -below[j]) - m * F / z
                ddF = -dF / z + (1 + m * m / (z * z)) * F
            vals += [F, s * dF]
            ders += [rho * dF * g, (dF + z * ddF) * g]
    return tuple(vals + ders)


def _central_width():
    return PIECE_WIDTH * PIECE_WIDTH


def _mp_field(ctx, c, a, m):
    """(mode, 16 values) of one field at c in mpmath, by the table's rule: the entire pair
    within |c| <= PIECE_WIDTH^2, the (unscaled) Bessel pair beyond."""
    if abs(c) <= _central_width():
        return [0, _entire_mp(ctx, c, a, m)]
    return [1 if c > 0 else 2, _scaled_mp(ctx, c, a, m)]


@functools.lru_cache(maxsize=64)
def _pipe_f_table(eta: float, m: int, pieces: int) -> np.ndarray:
    import mpmath

    tab, t, put = table_frame(8, pieces)
    tab[0, _HEADER, 0, 0] = eta
    tab[0, _HEADER, 0, 1] = m
    ctx = mpmath.MPContext()
    ctx.dps = TABLE_DPS
    cw = _central_width()
    am = ctx.mpf(eta)
    vals = np.array([[float(v) for v in _entire_mp(ctx, ctx.mpf(cw) * ctx.mpf(float(tk)), am, m)[:8]]
                     for tk in t]).T
    put(0, 0, vals, 1.0 / cw)
    for i in range(1, pieces):
        s = i * PIECE_WIDTH + 0.5 * PIECE_WIDTH * (t + 1.0)
        put(0, i, _scaled_scipy(1, s, eta, m), 2.0 / PIECE_WIDTH)  # d/ds; / (+-2 s) at run time
        put(1, i, _scaled_scipy(-1, s, eta, m), 2.0 / PIECE_WIDTH)
    return tab


def pipe_f_table(eta: float, m: int, s_max: float) -> np.ndarray:
    """The table of F(m,n) of a pipe for 0 <= sqrt(|c|) <= s_max: shape (2, 17, pieces,
    degree + 1). Piece 0 (|c| <= PIECE_WIDTH^2, kind 0): Pe, sigma_P at a and 1, Qe,
    sigma_Q at a and 1 as series in c; pieces i >= 1: the scaled (J_m, Y_m) pair (kind 0,
    c > 0; J also over its growth :func:`_j_growth`) or (I_m, K_m) pair (kind 1), values
    and r-derivatives at a and 1, in s. Slots
    8-15 hold the derivatives (in c on piece 0, in s elsewhere); slot 16 eta and m."""
    pieces = max(8, 1 << math.ceil(math.log2(max(s_max, 1.0) / PIECE_WIDTH + 1)))
    return _pipe_f_table(float(eta), int(m), pieces)


@register_jitable
def _slots16(tab, kind, i, t):
    return clenshaw8(tab, kind, 0, i, t) + clenshaw8(tab, kind, 8, i, t)


@numba.njit(cache=True)
def pipe_f_values(c, tab):
    """(mode, values) of one field at c: mode 0 the entire pair's 8 values and their
    c-derivatives, 1 the scaled (J, Y) pair, 2 the scaled (I, K) pair (values and
    c-derivatives); -1 outside the table."""
    cw = PIECE_WIDTH * PIECE_WIDTH
    if abs(c) <= cw:
        return 0, _slots16(tab, 0, 0, c / cw)
    s = math.sqrt(abs(c))
    i = int(s / PIECE_WIDTH)
    if i >= tab.shape[2]:
        nan = math.nan
        return -1, (nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan)
    kind = 0 if c > 0.0 else 1
    v = _slots16(tab, kind, i, 2.0 * (s - i * PIECE_WIDTH) / PIECE_WIDTH - 1.0)
    g = 1.0 / (2.0 * s) if kind == 0 else -1.0 / (2.0 * s)
    return 1 + kind, (v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8] * g, v[9] * g,
                      v[10] * g, v[11] * g, v[12] * g, v[13] * g, v[14] * g, v[15] * g)


# --------------------------------------------------------------------------------------
# Columns: entries (sigma_rr, sigma_rtheta, sigma_rz at a, then at 1) and their x- and
# w-partials. Radial data of one function: (F, F' at a; at 1; their c-derivatives).

@register_jitable
def _radial_entire(m, a, c, v, j, eps):
    """Radial data of the entire function in slots j..j+3 (F, sigma at a; at 1), with
    F' = eps m F / rho + c sigma."""
    Fa, sa, Fb, sb = v[j], v[j + 1], v[j + 2], v[j + 3]
    dFa, dsa, dFb, dsb = v[8 + j], v[9 + j], v[10 + j], v[11 + j]
    return (Fa, eps * m * Fa / a + c * sa, Fb, eps * m * Fb + c * sb,
            dFa, eps * m * dFa / a + sa + c * dsa, dFb, eps * m * dFb + sb + c * dsb)


@register_jitable
def _radial_pair(v, j):
    """Radial data of a scaled Bessel function in slots j..j+3."""
    return (v[j], v[j + 1], v[j + 2], v[j + 3], v[8 + j], v[9 + j], v[10 + j], v[11 + j])


@register_jitable
def _p_rows(x, dxb, XB, m, rho, F, Fp, dF, dFp, cx, cw):
    mm = m * m
    e1 = XB * F - 2.0 * Fp / rho + 2.0 * mm * F / (rho * rho)
    d1 = (XB + 2.0 * mm / (rho * rho)) * dF - 2.0 * dFp / rho
    e2 = -2.0 * m * (Fp / rho - F / (rho * rho))
    d2 = -2.0 * m * (dFp / rho - dF / (rho * rho))
    e3 = 2.0 * x * Fp
    return ((e1, e2, e3), (4.0 * x * F + d1 * cx, d2 * cx, 2.0 * Fp + 2.0 * x * dFp * cx),
            (dxb * F + d1 * cw, d2 * cw, 2.0 * x * dFp * cw))


@register_jitable
def _sv_rows(x, dxb, XB, B, m, rho, G, Gp, dG, dGp, cx, cw):
    mm = m * m
    u = -Gp / rho + mm * G / (rho * rho) - B * G
    du = -dGp / rho + mm * dG / (rho * rho) - G - B * dG  # d/dB, B = c
    v = Gp / rho - G / (rho * rho)
    dv = dGp / rho - dG / (rho * rho)
    return ((2.0 * x * u, -2.0 * m * x * v, XB * Gp),
            (2.0 * u + 2.0 * x * du * cx, -2.0 * m * v - 2.0 * m * x * dv * cx, 4.0 * x * Gp + XB * dGp * cx),
            (2.0 * x * du * cw, -2.0 * m * x * dv * cw, dxb * Gp + XB * dGp * cw))


@register_jitable
def _sh_rows(x, dxb, B, m, rho, G, Gp, dG, dGp, cx, cw):
    mm = m * m
    d1 = 2.0 * m * (dGp / rho - dG / (rho * rho))
    d2 = 2.0 * dGp / rho - 2.0 * mm * dG / (rho * rho) + G + B * dG
    e3 = m * x * G / rho
    return ((2.0 * m * (Gp / rho - G / (rho * rho)), 2.0 * Gp / rho - 2.0 * mm * G / (rho * rho) + B * G, e3),
            (d1 * cx, d2 * cx, m * G / rho + m * x * dG * cx / rho),
            (d1 * cw, d2 * cw, m * x * dG * cw / rho))


@register_jitable
def _div_rows(x, dxb, XB, m, rho, F, sg, dF, dsg, eps, k, cx, cw):
    """[SV(F) -+ x SH(F)] / B at rho (eps = +1 for Pe, -1 for Qe)."""
    u = k * sg / rho - F
    du = k * dsg / rho - dF
    v = 2.0 * k * sg / rho - F
    dv = 2.0 * k * dsg / rho - dF
    e3 = XB * sg - eps * m * F / rho
    d3 = XB * dsg - eps * m * dF / rho
    return ((2.0 * x * u, eps * x * v, e3),
            (2.0 * u + 2.0 * x * du * cx, eps * v + eps * x * dv * cx, 4.0 * x * sg + d3 * cx),
            (2.0 * x * du * cw, eps * x * dv * cw, dxb * sg + d3 * cw))


@register_jitable
def _join(ra, rb):
    """One column (entries, x-partials, w-partials) from its rows at a and at 1."""
    return ((ra[0][0], ra[0][1], ra[0][2], rb[0][0], rb[0][1], rb[0][2]),
            (ra[1][0], ra[1][1], ra[1][2], rb[1][0], rb[1][1], rb[1][2]),
            (ra[2][0], ra[2][1], ra[2][2], rb[2][0], rb[2][1], rb[2][2]))


@register_jitable
def _field_column(kind, x, dxb, XB, B, m, a, R, cx, cw):
    """Column of field ``kind`` (0 P, 1 SV, 2 SH) for radial data R."""
    Fa, Fpa, Fb, Fpb, dFa, dFpa, dFb, dFpb = R
    if kind == 0:
        return _join(_p_rows(x, dxb, XB, m, a, Fa, Fpa, dFa, dFpa, cx, cw),
                     _p_rows(x, dxb, XB, m, 1.0, Fb, Fpb, dFb, dFpb, cx, cw))
    if kind == 1:
        return _join(_sv_rows(x, dxb, XB, B, m, a, Fa, Fpa, dFa, dFpa, cx, cw),
                     _sv_rows(x, dxb, XB, B, m, 1.0, Fb, Fpb, dFb, dFpb, cx, cw))
    return _join(_sh_rows(x, dxb, B, m, a, Fa, Fpa, dFa, dFpa, cx, cw),
                 _sh_rows(x, dxb, B, m, 1.0, Fb, Fpb, dFb, dFpb, cx, cw))


@register_jitable
def _div_column(x, dxb, XB, m, a, v, j, eps, cx, cw):
    k = -(m + 1.0) if eps > 0 else m - 1.0
    return _join(_div_rows(x, dxb, XB, m, a, v[j], v[j + 1], v[8 + j], v[9 + j], eps, k, cx, cw),
                 _div_rows(x, dxb, XB, m, 1.0, v[j + 2], v[j + 3], v[10 + j], v[11 + j], eps, k, cx, cw))


@register_jitable
def pipe_f_columns(x, w, r, m, a, modA, vA, modB, vB):
    """The six columns (entries, x-partials, w-partials) and the sign that makes D one
    function across the switches of basis. Plain arithmetic: serves Numba and mpmath."""
    # (the entries depend on w only through A, B and XB: dA/dw = 2 r w, dB/dw = 2 w)
    return f_columns_along(x, w, r, m, a, modA, vA, modB, vB, 2.0 * r * w, 2.0 * w, -2.0 * w)


@register_jitable
def f_columns_along(x, w, r, m, a, modA, vA, modB, vB, dA, dB, dxb):
    """:func:`pipe_f_columns` with, in place of the w-partials, the partials along a
    direction in which A changes by ``dA``, B by ``dB`` and XB = x^2 - B by ``dxb``."""
    X = x * x
    B = w * w - X
    A = r * w * w - X
    XB = X - B
    sign = 1.0
    cx = -2.0 * x
    if modA == 0:
        RA1 = _radial_entire(m, a, A, vA, 0, 1.0)
        RA2 = _radial_entire(m, a, A, vA, 4, -1.0)
    else:
        RA1, RA2 = _radial_pair(vA, 0), _radial_pair(vA, 4)
        if modA == 1:
            sign = -1.0  # [Pe, Qe] = [J~, Y~] T with det T < 0 (Wronskians -2m/rho, 2/(pi rho))
    c0 = _field_column(0, x, dxb, XB, B, m, a, RA1, cx, dA)
    c1 = _field_column(0, x, dxb, XB, B, m, a, RA2, cx, dA)
    if modB == 0:
        RB1 = _radial_entire(m, a, B, vB, 0, 1.0)
        RB2 = _radial_entire(m, a, B, vB, 4, -1.0)
        c2 = _div_column(x, dxb, XB, m, a, vB, 0, 1.0, cx, dB)
        c3 = _div_column(x, dxb, XB, m, a, vB, 4, -1.0, cx, dB)
    else:
        # plain SV columns: a positive factor (det T)^2 / B^2 from the divided ones
        RB1, RB2 = _radial_pair(vB, 0), _radial_pair(vB, 4)
        c2 = _field_column(1, x, dxb, XB, B, m, a, RB1, cx, dB)
        c3 = _field_column(1, x, dxb, XB, B, m, a, RB2, cx, dB)
    c4 = _field_column(2, x, dxb, XB, B, m, a, RB1, cx, dB)
    c5 = _field_column(2, x, dxb, XB, B, m, a, RB2, cx, dB)
    return (c0, c1, c2, c3, c4, c5), sign


#: The 20 ways to pick three columns for the rows at r = a (the other three go with the
#: rows at r = 1) in the Laplace expansion, with the expansion's sign.
_SPLITS = tuple((i, j, k) + tuple(q for q in range(6) if q not in (i, j, k))
                + ((-1.0) ** (i + j + k + 1),)
                for i in range(6) for j in range(i + 1, 6) for k in range(j + 1, 6))


@register_jitable
def _d3(c0, c1, c2, o):
    """3x3 determinant of columns c0, c1, c2 in rows o, o+1, o+2."""
    return (c0[o] * (c1[o + 1] * c2[o + 2] - c2[o + 1] * c1[o + 2])
            - c1[o] * (c0[o + 1] * c2[o + 2] - c2[o + 1] * c0[o + 2])
            + c2[o] * (c0[o + 1] * c1[o + 2] - c1[o + 1] * c0[o + 2]))


@register_jitable
def _p3(c0, c1, c2, o):
    """3x3 permanent of the absolute values (as :func:`_d3`)."""
    return (abs(c0[o]) * (abs(c1[o + 1] * c2[o + 2]) + abs(c2[o + 1] * c1[o + 2]))
            + abs(c1[o]) * (abs(c0[o + 1] * c2[o + 2]) + abs(c2[o + 1] * c0[o + 2]))
            + abs(c2[o]) * (abs(c0[o + 1] * c1[o + 2]) + abs(c1[o + 1] * c0[o + 2])))


@register_jitable
def laplace6(cols, noise=False):
    """(D, D_x, D_w) of the 6x6, by its Laplace expansion in the rows at r = a and at
    r = 1 (each 3x3 minor's rounding is bounded by its own permanent, so small entries
    keep their relative weight). With ``noise``: (D, D_x, N) with N a first-order bound
    on the change of D under relative perturbations of one unit of every entry."""
    E = (cols[0][0], cols[1][0], cols[2][0], cols[3][0], cols[4][0], cols[5][0])
    Ex = (cols[0][1], cols[1][1], cols[2][1], cols[3][1], cols[4][1], cols[5][1])
    Ew = (cols[0][2], cols[1][2], cols[2][2], cols[3][2], cols[4][2], cols[5][2])
    D = 0.0 * E[0][0]
    Dx = 0.0 * E[0][0]
    Dw = 0.0 * E[0][0]
    for sp in _SPLITS:
        i, j, k, p, q, s, sg = sp
        ta = _d3(E[i], E[j], E[k], 0)
        tb = _d3(E[p], E[q], E[s], 3)
        D += sg * ta * tb
        tax = _d3(Ex[i], E[j], E[k], 0) + _d3(E[i], Ex[j], E[k], 0) + _d3(E[i], E[j], Ex[k], 0)
        tbx = _d3(Ex[p], E[q], E[s], 3) + _d3(E[p], Ex[q], E[s], 3) + _d3(E[p], E[q], Ex[s], 3)
        Dx += sg * (tax * tb + ta * tbx)
        if noise:
            Dw += _p3(E[i], E[j], E[k], 0) * abs(tb) + abs(ta) * _p3(E[p], E[q], E[s], 3)
        else:
            taw = _d3(Ew[i], E[j], E[k], 0) + _d3(E[i], Ew[j], E[k], 0) + _d3(E[i], E[j], Ew[k], 0)
            tbw = _d3(Ew[p], E[q], E[s], 3) + _d3(E[p], Ew[q], E[s], 3) + _d3(E[p], E[q], Ew[s], 3)
            Dw += sg * (taw * tb + ta * tbw)
    return D, Dx, Dw


#: laplace6_compiled's index tables: the 15 column pairs (a < b), the 20 triples with the
#: pair indices of their three 2x2 cofactors (j k, i k, i j), and per triple (as the
#: rows at r = a) the index of the complementary triple and the expansion's sign.
_PAIRS = np.array([(a, b) for a in range(6) for b in range(a + 1, 6)], dtype=np.int64)
_PAIR_OF = {(int(a), int(b)): n for n, (a, b) in enumerate(_PAIRS)}
_TRIPLES = np.array([(i, j, k, _PAIR_OF[(j, k)], _PAIR_OF[(i, k)], _PAIR_OF[(i, j)])
                     for i, j, k, *_ in _SPLITS], dtype=np.int64)
_COMPLEMENT = np.array([[int(n) for n, t in enumerate(_TRIPLES) if tuple(t[:3]) == tuple(sp[3:6])][0]
                        for sp in _SPLITS], dtype=np.int64)
_SPLIT_SIGN = np.array([sp[6] for sp in _SPLITS])


@numba.njit(cache=True)
def laplace6_compiled(cols, noise):
    """:func:`laplace6` for the compiled kernels, a third of its arithmetic: each half's
    2x2 minors of its last two rows (with their x- and w-partials, or for ``noise`` the
    permanents) are formed once for the 15 column pairs and shared by the 20 triples
    that expand along the first row. D is bit for bit laplace6's (the same products in
    the same order); the partials differ by rounding. (laplace6 stays for mpmath.)
    ``noise`` is 1.0 for laplace6's noise=True, 0.0 otherwise: a float, not a bool, so
    that Numba compiles one version rather than one per literal."""
    M = np.empty((3, 6, 6))  # [value / x-partial / w-partial, row, column]
    for c in range(6):
        for t in range(3):
            for i in range(6):
                M[t, i, c] = cols[c][t][i]
    T = np.empty((2, 3, 20))  # per half: minor, its x-partial, its w-partial (or permanent)
    m = np.empty((3, 15))
    for h in range(2):
        o = 3 * h
        for p in range(15):
            a, b = _PAIRS[p, 0], _PAIRS[p, 1]
            u1a, u1b, u2a, u2b = M[0, o + 1, a], M[0, o + 1, b], M[0, o + 2, a], M[0, o + 2, b]
            m[0, p] = u1a * u2b - u1b * u2a
            m[1, p] = (M[1, o + 1, a] * u2b + u1a * M[1, o + 2, b]
                       - M[1, o + 1, b] * u2a - u1b * M[1, o + 2, a])
            if noise > 0.0:
                m[2, p] = abs(u1a * u2b) + abs(u1b * u2a)
            else:
                m[2, p] = (M[2, o + 1, a] * u2b + u1a * M[2, o + 2, b]
                           - M[2, o + 1, b] * u2a - u1b * M[2, o + 2, a])
        for n in range(20):
            i, j, k = _TRIPLES[n, 0], _TRIPLES[n, 1], _TRIPLES[n, 2]
            pjk, pik, pij = _TRIPLES[n, 3], _TRIPLES[n, 4], _TRIPLES[n, 5]
            ei, ej, ek = M[0, o, i], M[0, o, j], M[0, o, k]
            T[h, 0, n] = ei * m[0, pjk] - ej * m[0, pik] + ek * m[0, pij]
            T[h, 1, n] = (M[1, o, i] * m[0, pjk] + ei * m[1, pjk] - M[1, o, j] * m[0, pik] - ej * m[1, pik]
                          + M[1, o, k] * m[0, pij] + ek * m[1, pij])
            if noise > 0.0:
                T[h, 2, n] = abs(ei) * m[2, pjk] + abs(ej) * m[2, pik] + abs(ek) * m[2, pij]
            else:
                T[h, 2, n] = (M[2, o, i] * m[0, pjk] + ei * m[2, pjk] - M[2, o, j] * m[0, pik]
                              - ej * m[2, pik] + M[2, o, k] * m[0, pij] + ek * m[2, pij])
    D = Dx = Dw = 0.0
    for n in range(20):
        c = _COMPLEMENT[n]
        sg = _SPLIT_SIGN[n]
        ta, tb = T[0, 0, n], T[1, 0, c]
        D += sg * ta * tb
        Dx += sg * (T[0, 1, n] * tb + ta * T[1, 1, c])
        if noise > 0.0:
            Dw += T[0, 2, n] * abs(tb) + abs(ta) * T[1, 2, c]
        else:
            Dw += sg * (T[0, 2, n] * tb + ta * T[1, 2, c])
    return D, Dx, Dw


@register_jitable
def combine_pipe_f(x, w, r, m, a, modA, vA, modB, vB, noise=False):
    """(D, D_x, D_w) of the pipe's F(m,n) matrix (with ``noise``: (D, D_x, N), see
    :func:`laplace6`), from the field data of :func:`pipe_f_values`."""
    cols, sign = pipe_f_columns(x, w, r, m, a, modA, vA, modB, vB)
    D, Dx, Dw = laplace6_compiled(cols, 1.0 if noise else 0.0)
    if noise:
        return sign * D, sign * Dx, Dw
    return sign * D, sign * Dx, sign * Dw


@numba.njit(cache=True)
def pipe_f_det(x, w, r, tab):
    """(D, D_x, D_w) of the pipe's F(m,n) equation at one point, from its table."""
    a = tab[0, _HEADER, 0, 0]
    m = tab[0, _HEADER, 0, 1]
    X = x * x
    mA, vA = pipe_f_values(r * w * w - X, tab)
    mB, vB = pipe_f_values(w * w - X, tab)
    if mA < 0 or mB < 0:
        return math.nan, math.nan, math.nan
    return combine_pipe_f(x, w, r, m, a, mA, vA, mB, vB)


#: Scale of the root-resolution bound (pipe_f_root_noise), in units of the double epsilon.
#: Calibrated against mpmath roots of the independent Gazis determinant (nu -0.9 to 0.49,
#: eta 0.1 to 0.99, m 1 to 5, 76 roots; tests/pochhammer/test_pipe_flexural.py): per unit
#: the bound N / |x D_x| was 0.7 to 1100 times the actual error (median 50, for errors
#: above 1e-14); 5 keeps it above every error measured by at least 3.5x. (Just above
#: cutoffs the errors reach 3.6 units: the tracer's decision, _tracer.root_noise, takes
#: twice this there and adds a term for the rounding of A and B.) (Perturbing the
#: table values in random sign patterns instead gave no tighter estimate for eight times
#: the cost.)
VALUE_ULPS = 5.0


@numba.njit(cache=True)
def _w_noise(x, w, r, tab):
    a = tab[0, _HEADER, 0, 0]
    m = tab[0, _HEADER, 0, 1]
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        X = x[i] * x[i]
        mA, vA = pipe_f_values(r * w[i] * w[i] - X, tab)
        mB, vB = pipe_f_values(w[i] * w[i] - X, tab)
        if mA < 0 or mB < 0:
            out[i] = math.inf
            continue
        N = combine_pipe_f(x[i], w[i], r, m, a, mA, vA, mB, vB, True)[2]
        den = abs(w[i] * combine_pipe_f(x[i], w[i], r, m, a, mA, vA, mB, vB)[2])
        out[i] = VALUE_ULPS * 2.220446049250313e-16 * N / den if den > 0.0 else math.inf
    return out


def pipe_f_root_noise(x, w, r, tab):
    """Relative uncertainty of the roots x at fixed w that the double-precision
    determinant can resolve: VALUE_ULPS * eps * N / |x D_x|, N the first-order bound of
    :func:`laplace6` (the entries' term of :func:`pipe_f_noise_terms`). (Thin walls lose
    digits to the near-cancellation of the rows at the two surfaces; the tracer
    polishes such roots in mpmath.)"""
    return pipe_f_noise_terms(np.asarray(x, dtype=float), np.asarray(w, dtype=float), r, tab)[0]


@register_jitable
def combine_pipe_f_ab(x, w, r, m, a, modA, vA, modB, vB):
    """(D, D_x, N, D_A, D_B) of the pipe's F(m,n) matrix: N as :func:`combine_pipe_f`'s
    with ``noise``, D_A the partial in A = r w^2 - x^2 at fixed x and B, D_B the partial
    in B = w^2 - x^2 at fixed x and A (XB = x^2 - B changes by -1), both with D's sign.
    (A switch of basis scales D by a factor whose own derivative times D vanishes at a
    root, where these partials are used.)"""
    cols, sign = f_columns_along(x, w, r, m, a, modA, vA, modB, vB, 1.0, 0.0, 0.0)
    D, Dx, D_A = laplace6_compiled(cols, 0.0)
    N = laplace6_compiled(cols, 1.0)[2]
    cols_b, _ = f_columns_along(x, w, r, m, a, modA, vA, modB, vB, 0.0, 1.0, -1.0)
    D_B = laplace6_compiled(cols_b, 0.0)[2]
    return sign * D, sign * Dx, N, sign * D_A, sign * D_B


@numba.njit(cache=True)
def pipe_f_noise_terms(x, w, r, tab):
    """The two terms of a pipe's F(m,n) root-resolution bound at each (x, w) (arrays),
    relative in x at fixed w: the entries' (:func:`pipe_f_root_noise`'s, bit for bit)
    and (|D_A| (|r w^2| + x^2) + |D_B| (w^2 + x^2)) / |x D_x|, the roots' change under one
    unit of rounding of A and B (analytic partials, from the same table values).
    Infinite where they cannot be formed."""
    a = tab[0, _HEADER, 0, 0]
    m = tab[0, _HEADER, 0, 1]
    n = x.shape[0]
    values = np.empty(n)
    ab = np.empty(n)
    for i in range(n):
        X = x[i] * x[i]
        u = w[i] * w[i]
        mA, vA = pipe_f_values(r * u - X, tab)
        mB, vB = pipe_f_values(u - X, tab)
        if mA < 0 or mB < 0 or X == 0.0:
            values[i] = ab[i] = math.inf
            continue
        _, Dx, N, D_A, D_B = combine_pipe_f_ab(x[i], w[i], r, m, a, mA, vA, mB, vB)
        den = abs(x[i] * Dx)
        v = VALUE_ULPS * 2.220446049250313e-16 * N / den if den > 0.0 else math.inf
        t = (abs(D_A) * (abs(r * u) + X) + abs(D_B) * (u + X)) / den if den > 0.0 else math.inf
        values[i] = v if math.isfinite(v) else math.inf
        ab[i] = t if math.isfinite(t) else math.inf
    return values, ab


def pipe_f_w_noise(x, w, r, tab):
    """The same bound as a relative uncertainty of the roots w at fixed x:
    VALUE_ULPS * eps * N / |w D_w| (F(1,1) near the origin)."""
    return _w_noise(np.asarray(x, dtype=float), np.asarray(w, dtype=float), r, tab)


def _lu(M):
    """LU with partial pivoting of a square list-of-rows matrix (any number type), in
    place: (rows, sign), or (None, 0) if a pivot is exactly zero."""
    n = len(M)
    sign = 1
    for j in range(n):
        p = max(range(j, n), key=lambda i: abs(M[i][j]))
        if M[p][j] == 0:
            return None, 0
        if p != j:
            M[j], M[p] = M[p], M[j]
            sign = -sign
        piv = M[j][j]
        for i in range(j + 1, n):
            f = M[i][j] / piv
            M[i][j] = f
            row, prow = M[i], M[j]
            for k in range(j + 1, n):
                row[k] -= f * prow[k]
    return M, sign


def _lu_trace(LU, perm_rows, inv_diag):
    """tr(M^-1 N) from M's LU factors (N's rows permuted as M's were; ``inv_diag`` the
    reciprocals of U's diagonal). Only the diagonal of U^-1 (L^-1 P N) is needed, so the
    back-substitution of column j stops at row j: 146 multiplications for a 6x6 where
    six full solves take 216."""
    n = len(LU)
    tr = 0
    for j in range(n):
        y = [perm_rows[i][j] for i in range(n)]
        for i in range(1, n):  # L y = P N e_j (unit lower)
            for k in range(i):
                y[i] -= LU[i][k] * y[k]
        for i in range(n - 1, j - 1, -1):  # rows j.. of U z = y
            for k in range(i + 1, n):
                y[i] -= LU[i][k] * y[k]
            y[i] *= inv_diag[i]
        tr += y[j]
    return tr


def mp_pipe_f_determinant(x, w, r, eta, m, ctx):
    """(D, D_x, D_w) of the same equation in the mpmath context ``ctx``: the entire pair
    from its series where |c| <= PIECE_WIDTH^2, the (unscaled) Bessel pairs beyond, so
    it is the table's function up to a positive factor. D by one LU, its partials by
    Jacobi's formula D tr(M^-1 M_x) from the same factors (the Laplace expansion's 280
    minors would cost ten times as much); an exactly singular M falls back to the
    expansion."""
    a = ctx.mpf(eta)
    x, w, r = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r)
    X = x * x
    out = _mp_field(ctx, r * w * w - X, a, m) + _mp_field(ctx, w * w - X, a, m)
    cols, sign = pipe_f_columns(x, w, r, ctx.mpf(m), a, *out)
    M, Mx, Mw = ([[cols[j][t][i] for j in range(6)] for i in range(6)] for t in range(3))
    # the row order LU picks: track it by factoring rows tagged with their index
    tagged = [row + [i] for i, row in enumerate(M)]
    LU, s = _lu([row[:] for row in tagged])
    if LU is None:
        return laplace6(cols)
    order = [int(row[6]) for row in LU]
    LU = [row[:6] for row in LU]
    D = s * ctx.fprod(LU[i][i] for i in range(6))
    inv_diag = [1 / LU[i][i] for i in range(6)]
    tx = _lu_trace(LU, [Mx[i] for i in order], inv_diag)
    tw = _lu_trace(LU, [Mw[i] for i in order], inv_diag)
    return sign * D, sign * D * tx, sign * D * tw


# --------------------------------------------------------------------------------------
# Cutoffs: at k = 0 the determinant factorises (Gazis 1959).

@register_jitable
def _k0_factors(w, r, m, a, mA, vA, mB, vB):
    """(axial shear, plane strain, permanent of the plane-strain 4x4) at k = 0."""
    cols, sign = pipe_f_columns(0.0 * w, w, r, m, a, mA, vA, mB, vB)
    sB = -1.0 if mB == 1 else 1.0  # the shear pair's own change of basis
    e2, e3 = cols[2][0], cols[3][0]
    c0, c1, c4, c5 = cols[0][0], cols[1][0], cols[4][0], cols[5][0]
    q = ((c0[0], c0[1], c0[3], c0[4]), (c1[0], c1[1], c1[3], c1[4]),
         (c4[0], c4[1], c4[3], c4[4]), (c5[0], c5[1], c5[3], c5[4]))
    return (sB * (e2[2] * e3[5] - e3[2] * e2[5]), sign * sB * _det4(q[0], q[1], q[2], q[3]),
            _perm4(q[0], q[1], q[2], q[3]))


@numba.njit(cache=True)
def pipe_f_k0_factors(w, r, tab):
    """(axial shear, plane strain, plane-strain permanent) at k = 0 for the frequencies
    w: the 2x2 of sigma_rz of the two SV columns, and the 4x4 of (sigma_rr, sigma_rtheta)
    of the P and SH columns, at r = a and 1; signs kept across the switches of basis."""
    a = tab[0, _HEADER, 0, 0]
    m = tab[0, _HEADER, 0, 1]
    shear = np.empty(w.shape[0])
    plane = np.empty(w.shape[0])
    perm = np.empty(w.shape[0])
    for i in range(w.shape[0]):
        mA, vA = pipe_f_values(r * w[i] * w[i], tab)
        mB, vB = pipe_f_values(w[i] * w[i], tab)
        if mA < 0 or mB < 0:
            shear[i] = plane[i] = perm[i] = math.nan
            continue
        shear[i], plane[i], perm[i] = _k0_factors(w[i], r, m, a, mA, vA, mB, vB)
    return shear, plane, perm


#: The plane-strain factor is computed again in mpmath where the double one cancels to
#: below this times its permanent (towards w = 0 its P and SH columns of each radial
#: function tend to one harmonic field: the factor vanishes as w^4 there, relative to
#: its entries).
K0_CANCEL = 1e-12


_K0_LOCAL = threading.local()


def _k0_context():
    """This thread's mpmath context for the k = 0 factors (making one costs 5 ms)."""
    ctx = getattr(_K0_LOCAL, "ctx", None)
    if ctx is None:
        import mpmath

        ctx = _K0_LOCAL.ctx = mpmath.MPContext()
    return ctx


def _plane_mp(w: float, r: float, eta: float, m: int, cancel: float) -> float:
    """The plane-strain factor at w in mpmath, with digits for its cancellation."""
    ctx = _k0_context()
    ctx.dps = 30 + int(math.ceil(max(0.0, -math.log10(max(cancel, 1e-300)))))
    a, wm, rm = ctx.mpf(eta), ctx.mpf(w), ctx.mpf(r)
    out = _mp_field(ctx, rm * wm * wm, a, m) + _mp_field(ctx, wm * wm, a, m)
    return float(_k0_factors(wm, rm, ctx.mpf(m), a, *out)[1])


@functools.lru_cache(maxsize=128)
def _pipe_f_cutoffs(r: float, eta: float, m: int, w_limit: float):
    from scipy.optimize import brentq, minimize_scalar

    tab = pipe_f_table(eta, m, w_limit + 2.0)
    step = min(0.01, math.pi * (1.0 - eta) / 60.0)
    grid = np.arange(step, w_limit + 2 * step, step)
    shear, plane, perm = pipe_f_k0_factors(grid, r, tab)
    ratio = np.abs(plane) / perm
    noisy = ratio < K0_CANCEL  # where the double factor has cancelled (towards w = 0)
    for i in np.flatnonzero(noisy):
        plane[i] = _plane_mp(float(grid[i]), r, eta, m, float(ratio[i]))
    cancel = float(np.min(ratio[noisy])) if noisy.any() else 1.0

    def plane_double(v):
        return float(pipe_f_k0_factors(np.array([v]), r, tab)[1][0])

    def plane_mp(v):
        return _plane_mp(v, r, eta, m, cancel)

    def shear_at(v):
        return float(pipe_f_k0_factors(np.array([v]), r, tab)[0][0])

    out, why = [], []
    for name, vals in (("axial shear", shear), ("plane strain", plane)):
        def f_of(i, name=name):
            """The factor to refine cell i with: mpmath where the double one cancelled."""
            if name == "axial shear":
                return shear_at
            return plane_mp if noisy[max(i - 1, 0):i + 2].any() else plane_double

        sg = np.sign(vals)
        roots = [brentq(f_of(i), grid[i], grid[i + 1], xtol=1e-15, rtol=8.9e-16)
                 for i in np.flatnonzero(sg[:-1] * sg[1:] < 0)]
        # a pair of roots inside one cell: a local extremum of |f| without a sign change
        av = np.abs(vals)
        for i in np.flatnonzero((av[1:-1] < av[:-2]) & (av[1:-1] < av[2:]) & (sg[:-2] == sg[1:-1])
                                & (sg[1:-1] == sg[2:])) + 1:
            s0, f = sg[i], f_of(i)
            res = minimize_scalar(lambda v: s0 * f(v), bounds=(grid[i - 1], grid[i + 1]),
                                  method="bounded", options={"xatol": 1e-14})
            if np.sign(f(res.x)) != s0:
                roots.append(brentq(f, grid[i - 1], res.x, xtol=1e-15, rtol=8.9e-16))
                roots.append(brentq(f, res.x, grid[i + 1], xtol=1e-15, rtol=8.9e-16))
        for v in roots:
            if v <= w_limit:
                out.append(v)
                why.append(name)
    idx = np.argsort(out, kind="stable")
    w = np.asarray(out, dtype=float)[idx]
    factor = np.asarray(why, dtype=object)[idx]
    w.flags.writeable = False
    factor.flags.writeable = False
    return w, factor


def pipe_f_cutoffs(r: float, eta: float, m: int, w_limit: float):
    """Exact cutoffs w = omega b / c_s of F(m,n) of a pipe up to ``w_limit`` and the
    factor of each ("axial shear": J_m'(beta a) Y_m'(beta b) - J_m'(beta b) Y_m'(beta a) = 0;
    "plane strain": the in-plane vibration of the ring). F(1,1) at w = 0 (a rigid
    translation) is not listed."""
    limit = 2.0 ** math.ceil(math.log2(max(float(w_limit), 8.0)))
    w, why = _pipe_f_cutoffs(float(r), float(eta), int(m), limit)
    keep = w <= w_limit
    return w[keep], why[keep]
