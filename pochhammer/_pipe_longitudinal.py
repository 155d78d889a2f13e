"""L(0,n) of a pipe: Gazis's frequency equation in a real form that is smooth across the
lines of phase speed c_p and c_s, and stable at high frequency.

Dimensionless variables of the pipe (outer radius b = 1, inner radius a = eta):
``x = k b``, ``w = omega b / c_s``, ``r = (c_s/c_p)^2``, ``A = r w^2 - x^2``,
``B = w^2 - x^2``. The fields (Gazis 1959) are the dilatational P and the shear SV
potentials, each a solution F of ``F'' + F'/r + c F = 0`` (c = A for P, B for SV). Their
tractions on a surface r = const, divided by mu (u_z carrying a factor i), are

    P(F):   sigma_rr = (x^2 - B) F - 2 F'/r,        sigma_rz = 2 x F'
    SV(G):  sigma_rr = -2 x (G'/r + B G),           sigma_rz = (x^2 - B) G'

and the frequency equation is the 4x4 determinant of (sigma_rr, sigma_rz) at r = a and
r = 1 of two independent solutions of each field.

Near the lines A = 0 and B = 0 the classical Bessel basis (J0, Y0 or I0, K0) changes
form and carries a logarithm, and the SV field vanishes as B. The basis used there is
the fundamental one at r = a (y1(a) = 1, y1'(a) = 0; y2(a) = 0, y2'(a) = 1), entire and
real in c for fixed r, with the SV column of y1 divided by B (its y1'/B is entire as
well): columns P(y1), P(y2), SV(y1)/B, SV(y2). The determinant is then an entire, real,
even function of x whose only zeros are the modes.

Where c = -t^2 is strongly negative the fundamental basis is ill-conditioned: y1 and y2
both grow as exp(t (1 - a)) towards r = 1, and the combinations that stay small there
cancel (the rounding of the determinant grows as exp(2 t (1 - a)) relative to it). From
t (1 - a) >= SWITCH_TH on, the pair is therefore taken as the exponentially scaled
(I0(t r) e^{-t}, K0(t r) e^{t a}), which keeps every entry bounded. The two bases span
the same space: [y1, y2] = [I0, K0] T with det T = -a, and for the SV pair
(y1/B, y2) the factor is -a/B, so the determinant changes only by a positive factor (and
the sign of -a, kept) across the switch: the roots and the ratio D/D_w Newton uses are
the same on both sides.

The fundamental values are tabulated per eta (Chebyshev pieces, as the solid rod's Bessel
set): within |c| <= PIECE_WIDTH^2 by one Chebyshev series in c computed in mpmath (so the
cancellation of the logarithms in the J/Y form near c = 0 never enters), beyond it in
s = sqrt(|c|) from SciPy. Their c-derivatives are the derivatives of those series.

References
----------
D. C. Gazis, J. Acoust. Soc. Am. 31 (1959) 568-578.
"""

from __future__ import annotations

import functools
import math

import numba
import numpy as np
from numba.extending import register_jitable

from ._bessel_table import PIECE_WIDTH, clenshaw8, table_frame
from ._mp_bessel import ik_n1_n, jy_n1_n

__all__ = ["SWITCH_TH", "pipe_table", "pipe_det", "pipe_det_noise", "mp_pipe_determinant", "pipe_cutoffs",
           "combine_pipe_l", "combine_pipe_l_ab",
           "mp_pipe_values", "noise_of_values"]

#: The (I0, K0) pair replaces the fundamental pair where t (1 - eta) reaches this (at the
#: first table piece boundary beyond it): there the fundamental determinant's rounding is
#: at most about exp(2 (SWITCH_TH + 2 (1 - eta))) ~ 1e3 ulp.
SWITCH_TH = 1.0
#: Slots of the pipe table: 8 functions, then the header (eta, switch piece).
_HEADER = 8

#: mpmath digits of the table's central piece (|c| <= PIECE_WIDTH^2).
TABLE_DPS = 40


def _fundamental_values(s, a, z0, z1, w0, w1, z0a, z1a, w0a, w1a, pi):
    """(y1, y1'/c, y2, y2') at r = 1 for c = s^2 > 0 from (J, Y) = (z, w) of orders 0, 1
    at s and s a (plain arithmetic, as :func:`_fundamental_terms`)."""
    h = pi * a / 2
    return (h * s * (w0 * z1a - z0 * w1a), h * (z1 * w1a - w1 * z1a), h * (w0 * z0a - z0 * w0a),
            h * s * (z1 * w0a - w1 * z0a))


def _fundamental_terms(positive, s, a, z0, z1, w0, w1, z0a, z1a, w0a, w1a, pi):
    """(y1, y1'/c, y2, y2') at r = 1 and their s-derivatives, from the Bessel pair at s
    and s a: (z, w) = (J, Y) for c = s^2 > 0, (I, K) for c = -s^2 < 0. Plain arithmetic,
    so one formula serves SciPy arrays and mpmath numbers."""
    sa = s * a
    if positive:
        dz1, dw1 = z0 - z1 / s, w0 - w1 / s  # J1'(z) = J0 - J1 / z
        dz1a, dw1a = z0a - z1a / sa, w0a - w1a / sa
        h = pi * a / 2
        v1 = w0 * z1a - z0 * w1a
        v4 = z1 * w0a - w1 * z0a
        vals = _fundamental_values(s, a, z0, z1, w0, w1, z0a, z1a, w0a, w1a, pi)
        ds = (h * v1 + h * s * (-w1 * z1a + a * w0 * dz1a + z1 * w1a - a * z0 * dw1a),
              h * (dz1 * w1a + a * z1 * dw1a - dw1 * z1a - a * w1 * dz1a),
              h * (-w1 * z0a - a * w0 * z1a + z1 * w0a + a * z0 * w1a),
              h * v4 + h * s * (dz1 * w0a - a * z1 * w1a - dw1 * z0a + a * w1 * z1a))
        return vals, ds
    dz1, dw1 = z0 - z1 / s, -w0 - w1 / s  # I1' = I0 - I1 / z, K1' = -K0 - K1 / z
    dz1a, dw1a = z0a - z1a / sa, -w0a - w1a / sa
    v1 = z0 * w1a + w0 * z1a
    v4 = z1 * w0a + w1 * z0a
    vals = (s * a * v1, a * (w1 * z1a - z1 * w1a), a * (z0 * w0a - w0 * z0a), a * s * v4)
    ds = (a * v1 + s * a * (z1 * w1a + a * z0 * dw1a - w1 * z1a + a * w0 * dz1a),
          a * (dw1 * z1a + a * w1 * dz1a - dz1 * w1a - a * z1 * dw1a),
          a * (z1 * w0a - a * z0 * w1a + w1 * z0a - a * w0 * z1a),
          a * v4 + a * s * (dz1 * w0a - a * z1 * w1a + dw1 * z0a + a * w1 * z1a))
    return vals, ds


def _fundamental_scipy(c_sign, s, a):
    """(y1, y1'/c, y2, y2') at r = 1 for c = c_sign s^2 (s > 0), from SciPy."""
    from scipy import special as sp

    sa = s * a
    if c_sign > 0:
        bessel = (sp.j0(s), sp.j1(s), sp.y0(s), sp.y1(s), sp.j0(sa), sp.j1(sa), sp.y0(sa), sp.y1(sa))
    else:  # used below the switch only, where e^{s} stays far from overflow
        es, esa = np.exp(s), np.exp(sa)
        bessel = (sp.i0e(s) * es, sp.i1e(s) * es, sp.k0e(s) / es, sp.k1e(s) / es,
                  sp.i0e(sa) * esa, sp.i1e(sa) * esa, sp.k0e(sa) / esa, sp.k1e(sa) / esa)
    return _fundamental_terms(c_sign > 0, s, a, *bessel, math.pi)[0]


def _modified_scaled(s, a):
    """The scaled (I0, K0) pair's values at r = a and 1 (c = -s^2)."""
    from scipy import special as sp

    sa = s * a
    e1 = np.exp(-s * (1.0 - a))  # I(t a) e^{-t} = I0e(t a) e^{-t(1-a)}; K(t) e^{t a} likewise
    return (sp.i0e(sa) * e1, sp.i1e(sa) * e1, sp.i0e(s), sp.i1e(s),
            sp.k0e(sa), sp.k1e(sa), sp.k0e(s) * e1, sp.k1e(s) * e1)


def _fundamental_mp(ctx, c, a):
    """(y1, y1'/c, y2, y2') at r = 1 and their c-derivatives, in mpmath (real c != 0;
    c = 0: the values, with derivatives by ``ctx.diff``)."""
    if c == 0:
        vals = (ctx.mpf(1), (a * a - 1) / 2, -a * ctx.log(a), a)
        return vals + tuple(ctx.diff(lambda cc, j=j: _fundamental_mp(ctx, cc, a)[j], c)
                            for j in range(4))
    s = ctx.sqrt(abs(c))
    sa = s * a
    pairs = jy_n1_n if c > 0 else ik_n1_n
    (z0, w0), (z1, w1) = pairs(ctx, 1, s)
    (z0a, w0a), (z1a, w1a) = pairs(ctx, 1, sa)
    vals, ds = _fundamental_terms(c > 0, s, a, z0, z1, w0, w1, z0a, z1a, w0a, w1a, ctx.pi)
    g = 1 / (2 * s) if c > 0 else -1 / (2 * s)  # d/dc = (d/ds) / (dc/ds), c = +-s^2
    return vals + tuple(d * g for d in ds)


def fundamental_values_mp(ctx, c, a):
    """(y1, y1'/c, y2, y2') at r = 1 for real c > 0 in mpmath, without the derivatives
    (half the cost of :func:`_fundamental_mp`)."""
    s = ctx.sqrt(c)
    (z0, w0), (z1, w1) = jy_n1_n(ctx, 1, s)
    (z0a, w0a), (z1a, w1a) = jy_n1_n(ctx, 1, s * a)
    return _fundamental_values(s, a, z0, z1, w0, w1, z0a, z1a, w0a, w1a, ctx.pi)


def switch_piece(eta: float) -> int:
    """First table piece (in s = sqrt(-c)) where the (I0, K0) pair is used."""
    return max(1, math.ceil(SWITCH_TH / ((1.0 - eta) * PIECE_WIDTH)))


@functools.lru_cache(maxsize=32)
def _pipe_table(eta: float, pieces: int) -> np.ndarray:
    import mpmath

    tab, t, put = table_frame(4, pieces)
    sw = switch_piece(eta)
    tab[0, _HEADER, 0, 0] = eta
    tab[0, _HEADER, 0, 1] = sw
    # central piece: c in [-W^2, W^2], Chebyshev in c, mpmath values
    ctx = mpmath.MPContext()
    ctx.dps = TABLE_DPS
    cw = PIECE_WIDTH * PIECE_WIDTH
    am = ctx.mpf(eta)
    vals = np.array([[float(v) for v in _fundamental_mp(ctx, ctx.mpf(cw) * ctx.mpf(float(tk)), am)[:4]]
                     for tk in t]).T
    put(0, 0, vals, 1.0 / cw)  # both signs of c: pipe_values reads it as kind 0
    for i in range(1, pieces):
        s = i * PIECE_WIDTH + 0.5 * PIECE_WIDTH * (t + 1.0)
        put(0, i, _fundamental_scipy(1, s, eta), 2.0 / PIECE_WIDTH)  # d/ds, /(2 s) at run time
        if i < sw:
            put(1, i, _fundamental_scipy(-1, s, eta), 2.0 / PIECE_WIDTH)
        else:
            put(1, i, _modified_scaled(s, eta), None)
    return tab


def pipe_table(eta: float, s_max: float) -> np.ndarray:
    """The pipe's table for 0 <= sqrt(|c|) <= s_max: shape (2, 9, pieces, degree + 1).

    Kind 0 (c >= 0) and kind 1 (c < 0), slots y1, y1'/c, y2, y2' and their derivatives in
    c (piece 0, a series in c) or in s (other pieces); in kind 1 from the switch piece on,
    the scaled I0, I1 at (a, 1) and K0, K1 at (a, 1). Slot 8 holds eta and the switch piece.
    """
    pieces = max(8, 1 << math.ceil(math.log2(max(s_max, 1.0) / PIECE_WIDTH + 1)))
    return _pipe_table(float(eta), pieces)


@register_jitable
def _slots(tab, kind, i, t):
    """The eight functions of table piece i at its local variable t."""
    return clenshaw8(tab, kind, 0, i, t)


@numba.njit(cache=True)
def pipe_values(c, tab):
    """(mode, t, values) of one pair at c from the table: mode 0 the fundamental values and
    their c-derivatives, mode 1 the scaled (I0, K0) values (t = sqrt(-c)); mode -1 outside
    the table."""
    cw = PIECE_WIDTH * PIECE_WIDTH
    if abs(c) <= cw:
        return 0, 0.0, _slots(tab, 0, 0, c / cw)
    s = math.sqrt(abs(c))
    i = int(s / PIECE_WIDTH)
    nan = math.nan
    if i >= tab.shape[2]:
        return -1, s, (nan, nan, nan, nan, nan, nan, nan, nan)
    kind = 0 if c > 0.0 else 1
    v = _slots(tab, kind, i, 2.0 * (s - i * PIECE_WIDTH) / PIECE_WIDTH - 1.0)
    if kind == 1 and i >= int(tab[0, _HEADER, 0, 1]):
        return 1, s, v
    g = 1.0 / (2.0 * s) if kind == 0 else -1.0 / (2.0 * s)  # d/dc = (d/ds) / (dc/ds)
    return 0, s, (v[0], v[1], v[2], v[3], v[4] * g, v[5] * g, v[6] * g, v[7] * g)


@numba.njit(cache=True)
def pipe_det(x, w, r, tab, nu0):
    """(D, D_x, D_w) of the pipe's L(0,n) equation at one point, from its table; with
    ``nu0`` (nu = 0, r = 1/2) divided by its exact plane-wave factor A."""
    a = tab[0, _HEADER, 0, 0]
    X = x * x
    mA, tA, vA = pipe_values(r * w * w - X, tab)
    mB, tB, vB = pipe_values(w * w - X, tab)
    if mA < 0 or mB < 0:
        return math.nan, math.nan, math.nan
    return combine_pipe_l(x, w, r, a, mA, tA, vA, mB, tB, vB, nu0)


@register_jitable
def _pair_columns(x, XB, a, cx, cw, dxb, F):
    """P-field column (c = A) of one radial function: entries (rr_a, rz_a, rr_b, rz_b),
    their x-partials and their partials along a direction in which c changes by ``cw``
    and XB = x^2 - B by ``dxb`` (the w-partial: 2 r w, -2 w); F = (F, F' at a; F, F' at
    1; their c-derivatives)."""
    Fa, Fpa, Fb, Fpb, dFa, dFpa, dFb, dFpb = F
    ga = XB * dFa - 2.0 * dFpa / a
    gb = XB * dFb - 2.0 * dFpb
    return ((XB * Fa - 2.0 * Fpa / a, 2.0 * x * Fpa, XB * Fb - 2.0 * Fpb, 2.0 * x * Fpb),
            (4.0 * x * Fa + ga * cx, 2.0 * Fpa + 2.0 * x * dFpa * cx,
             4.0 * x * Fb + gb * cx, 2.0 * Fpb + 2.0 * x * dFpb * cx),
            (dxb * Fa + ga * cw, 2.0 * x * dFpa * cw, dxb * Fb + gb * cw,
             2.0 * x * dFpb * cw))


@register_jitable
def _sv_columns(x, XB, B, a, cx, cw, dxb, G):
    """SV-field column (c = B) of one radial function, as :func:`_pair_columns` (``cw``
    the change of B, which its entries also carry explicitly)."""
    Ga, Gpa, Gb, Gpb, dGa, dGpa, dGb, dGpb = G
    ha = dGpa / a + Ga + B * dGa  # d/dB of (G'/r + B G) at r = a
    hb = dGpb + Gb + B * dGb
    return ((-2.0 * x * (Gpa / a + B * Ga), XB * Gpa, -2.0 * x * (Gpb + B * Gb), XB * Gpb),
            (-2.0 * (Gpa / a + B * Ga) - 2.0 * x * ha * cx, 4.0 * x * Gpa + XB * dGpa * cx,
             -2.0 * (Gpb + B * Gb) - 2.0 * x * hb * cx, 4.0 * x * Gpb + XB * dGpb * cx),
            (-2.0 * x * ha * cw, dxb * Gpa + XB * dGpa * cw,
             -2.0 * x * hb * cw, dxb * Gpb + XB * dGpb * cw))


@register_jitable
def _modified_pair(a, t, v):
    """(I0(t r), K0(t r)) radial data at a and 1 with c-derivatives (d t / dc = -1 / (2t))."""
    i0a, i1a, i0b, i1b, k0a, k1a, k0b, k1b = v
    return ((i0a, t * i1a, i0b, t * i1b, -a * i1a / (2.0 * t), -a * i0a / 2.0, -i1b / (2.0 * t),
             -i0b / 2.0),
            (k0a, -t * k1a, k0b, -t * k1b, a * k1a / (2.0 * t), -a * k0a / 2.0, k1b / (2.0 * t),
             -k0b / 2.0))


@register_jitable
def _l_columns(x, w, r, a, modA, tA, vA, modB, tB, vB, nu0, dA, dB, dxb):
    """The four columns (entries, x-partials, partials along a direction in which A
    changes by ``dA``, B by ``dB`` and XB = x^2 - B by ``dxb``) and the factor of the
    basis change; see :func:`combine_pipe_l` for the arguments."""
    X = x * x
    B = w * w - X
    A = r * w * w - X
    XB = X - B
    # the A pair (P field): c = A, dc/dx = -2x
    if modA == 0:
        y1, q1, y2, p2, dy1, dq1, dy2, dp2 = vA
        if nu0:
            u, du, cx = y1 + q1, dy1 + dq1, -2.0 * x
            c0 = ((-2.0, 0.0, -2.0 * u, 2.0 * x * q1),
                  (0.0, 0.0, -2.0 * du * cx, 2.0 * q1 + 2.0 * x * dq1 * cx),
                  (0.0, 0.0, -2.0 * du * dA, 2.0 * x * dq1 * dA))
        else:
            c0 = _pair_columns(x, XB, a, -2.0 * x, dA, dxb, (1.0, 0.0, y1, A * q1, 0.0, 0.0, dy1, q1 + A * dq1))
        c1 = _pair_columns(x, XB, a, -2.0 * x, dA, dxb, (0.0, 1.0, y2, p2, 0.0, 0.0, dy2, dp2))
        fac = 1.0
    else:
        Fi, Fk = _modified_pair(a, tA, vA)
        c0 = _pair_columns(x, XB, a, -2.0 * x, dA, dxb, Fi)
        c1 = _pair_columns(x, XB, a, -2.0 * x, dA, dxb, Fk)
        fac = -a  # det of the basis change [y1, y2] = [I0, K0] T
        if nu0:
            fac = fac / A
    # the B pair (SV field): c = B, dc/dx = -2x
    cx = -2.0 * x
    if modB == 0:
        y1, q1, y2, p2, dy1, dq1, dy2, dp2 = vB
        # SV(y1) / B, with y1'/B = q1: at r = a (-2x, 0); at r = 1 (-2x (q1 + y1), (x^2 - B) q1)
        u = q1 + y1
        du = dq1 + dy1
        c2 = ((-2.0 * x, 0.0, -2.0 * x * u, XB * q1),
              (-2.0, 0.0, -2.0 * u - 2.0 * x * du * cx, 4.0 * x * q1 + XB * dq1 * cx),
              (0.0, 0.0, -2.0 * x * du * dB, dxb * q1 + XB * dq1 * dB))
        c3 = _sv_columns(x, XB, B, a, cx, dB, dxb, (0.0, 1.0, y2, p2, 0.0, 0.0, dy2, dp2))
    else:
        Gi, Gk = _modified_pair(a, tB, vB)
        c2 = _sv_columns(x, XB, B, a, cx, dB, dxb, Gi)
        c3 = _sv_columns(x, XB, B, a, cx, dB, dxb, Gk)
        fac = fac * (-a / B)  # [SV(y1)/B, SV(y2)] = [SV(I0), SV(K0)] T', det T' = -a / B > 0
    return c0, c1, c2, c3, fac


@register_jitable
def _minors(c0, c1, c2, c3, p):
    """The 2x2 minors of rows p, p + 1 of the column pairs 01, 02, 03, 12, 13, 23."""
    return (_minor(c0, c1, p), _minor(c0, c2, p), _minor(c0, c3, p), _minor(c1, c2, p), _minor(c1, c3, p),
            _minor(c2, c3, p))


@register_jitable
def _d_minors(c0, c1, c2, c3, p, t):
    """The partials of :func:`_minors` whose column partials are in row ``t``."""
    a0, a1, a2, a3 = c0[0], c1[0], c2[0], c3[0]
    d0, d1, d2, d3 = c0[t], c1[t], c2[t], c3[t]
    return (_minor(d0, a1, p) + _minor(a0, d1, p), _minor(d0, a2, p) + _minor(a0, d2, p),
            _minor(d0, a3, p) + _minor(a0, d3, p), _minor(d1, a2, p) + _minor(a1, d2, p),
            _minor(d1, a3, p) + _minor(a1, d3, p), _minor(d2, a3, p) + _minor(a2, d3, p))


@register_jitable
def _expand(m, n):
    """The 4x4's determinant by its Laplace expansion, from the minors m of rows 0, 1 and
    n of rows 2, 3 (both as :func:`_minors`)."""
    return m[0] * n[5] - m[1] * n[4] + m[2] * n[3] + m[3] * n[2] - m[4] * n[1] + m[5] * n[0]


@register_jitable
def _d_along(c0, c1, c2, c3, t, m, n):
    """The partial of the 4x4's determinant whose column partials are in row ``t``, from
    the value rows' minors m, n: the minors' own partials, shared by the six products
    (40 % of the arithmetic of four determinants with one column replaced)."""
    return _expand(_d_minors(c0, c1, c2, c3, 0, t), n) + _expand(m, _d_minors(c0, c1, c2, c3, 2, t))


@register_jitable
def combine_pipe_l(x, w, r, a, modA, tA, vA, modB, tB, vB, nu0=False):
    """Determinant D of the pipe's L(0,n) matrix and its partials (D, D_x, D_w).

    ``vA``/``vB``: the 8 values of the A and B pair. ``mod`` 0: the fundamental pair
    (y1, y1'/c, y2, y2' at r = 1 and their c-derivatives); 1: the (I0, K0) pair (I0(ta),
    I1(ta), I0(t), I1(t), K0(ta), K1(ta), K0(t), K1(t); any positive scale per function
    set), t = sqrt(-c). With ``nu0`` (only for r = 1/2, nu = 0) D / A: there the
    plane wave omega = c_p k (u_z uniform, A = 0) is an exact mode of every radius ratio,
    and the column P(y1) is A times (-2, 0, -2 (y1 + y1'/A), 2 x y1'/A) exactly; the
    tracer adds that line in closed form. Plain arithmetic only, so one formula serves
    Numba and mpmath.
    """
    # (the entries depend on w only through A, B and XB: dA/dw = 2 r w, dB/dw = 2 w)
    c0, c1, c2, c3, fac = _l_columns(x, w, r, a, modA, tA, vA, modB, tB, vB, nu0,
                                     2.0 * r * w, 2.0 * w, -2.0 * w)
    m, n = _minors(c0[0], c1[0], c2[0], c3[0], 0), _minors(c0[0], c1[0], c2[0], c3[0], 2)
    D = _expand(m, n)
    Dx = _d_along(c0, c1, c2, c3, 1, m, n)
    Dw = _d_along(c0, c1, c2, c3, 2, m, n)
    # the basis change only scales D (its sign kept); its derivative drops out of D / D_w
    return fac * D, fac * Dx, fac * Dw


@register_jitable
def combine_pipe_l_ab(x, w, r, a, modA, tA, vA, modB, tB, vB, nu0):
    """(D, D_x, D_w, P, D_A, D_B) of :func:`combine_pipe_l`: P the permanent of |M| (what
    relative rounding of the entries can change D by), D_A the partial in A = r w^2 - x^2
    at fixed x and B, D_B the partial in B = w^2 - x^2 at fixed x and A (so XB = x^2 - B
    changes by -1), each times the same factor; D_w = 2 w (r D_A + D_B). D and D_x are
    combine_pipe_l's, bit for bit. (Of the basis change's scale only D's own factor is
    kept: its derivative times D vanishes at a root, where these partials are used.)"""
    c0, c1, c2, c3, fac = _l_columns(x, w, r, a, modA, tA, vA, modB, tB, vB, nu0, 1.0, 0.0, 0.0)
    m, n = _minors(c0[0], c1[0], c2[0], c3[0], 0), _minors(c0[0], c1[0], c2[0], c3[0], 2)
    D = _expand(m, n)
    Dx = _d_along(c0, c1, c2, c3, 1, m, n)
    D_A = _d_along(c0, c1, c2, c3, 2, m, n)
    b0, b1, b2, b3, _ = _l_columns(x, w, r, a, modA, tA, vA, modB, tB, vB, nu0, 0.0, 1.0, -1.0)
    D_B = _d_along(b0, b1, b2, b3, 2, m, n)  # (the same value rows)
    P = _perm4(c0[0], c1[0], c2[0], c3[0])
    return fac * D, fac * Dx, 2.0 * w * fac * (r * D_A + D_B), fac * P, fac * D_A, fac * D_B


@register_jitable
def _minor(ci, cj, p):
    """2x2 minor of columns ci, cj in rows p, p + 1."""
    return ci[p] * cj[p + 1] - cj[p] * ci[p + 1]


@register_jitable
def _det4(c0, c1, c2, c3):
    """Determinant of the 4x4 with columns c0..c3, by its Laplace expansion in the rows at
    r = a (0, 1) and at r = 1 (2, 3)."""
    return _expand(_minors(c0, c1, c2, c3, 0), _minors(c0, c1, c2, c3, 2))


def mp_pipe_values(x, w, r, eta, ctx, scaled=False, fields=(True, True)):
    """(modA, tA, vA, modB, tB, vB) of :func:`combine_pipe_l` in the mpmath context
    ``ctx`` at the exact A = r w^2 - x^2 and B = w^2 - x^2 of the mpf (or float) x, w, r,
    the pair of each field chosen by the same rule as the table's; the (I0, K0) pair
    unscaled, or with ``scaled`` as the table holds it (I-set times e^{-t}, K-set times
    e^{t a}, which keeps its entries bounded in double precision). ``fields``: which of
    the two (A, B) to compute; a field not asked for is (None, None, None)."""
    a = ctx.mpf(eta)
    x, w, r = ctx.mpf(x), ctx.mpf(w), ctx.mpf(r)
    X = x * x
    s_switch = switch_piece(float(eta)) * PIECE_WIDTH
    out = []
    for c, wanted in zip((r * w * w - X, w * w - X), fields):
        if not wanted:
            out += [None, None, None]
        elif c < 0 and ctx.sqrt(-c) >= s_switch:
            t = ctx.sqrt(-c)
            (i0a, k0a), (i1a, k1a) = ik_n1_n(ctx, 1, t * a)
            (i0, k0), (i1, k1) = ik_n1_n(ctx, 1, t)
            ei, ek = (ctx.exp(-t), ctx.exp(t * a)) if scaled else (1, 1)
            out += [1, t, (i0a * ei, i1a * ei, i0 * ei, i1 * ei, k0a * ek, k1a * ek, k0 * ek, k1 * ek)]
        else:
            out += [0, ctx.mpf(0), _fundamental_mp(ctx, c, a)]
    return tuple(out)


def mp_pipe_determinant(x, w, r, eta, ctx, nu0=False):
    """(D, D_x, D_w) of the same equation in the mpmath context ``ctx`` (the values of
    :func:`mp_pipe_values`, so it is the same function up to a positive factor)."""
    return combine_pipe_l(ctx.mpf(x), ctx.mpf(w), ctx.mpf(r), ctx.mpf(eta), *mp_pipe_values(x, w, r, eta, ctx), nu0)


def _radial_factor(w, r, eta):
    """k = 0 radial factor: the 2x2 of sigma_rr of P(J0), P(Y0) at r = eta and 1."""
    from scipy import special as sp

    al = w * math.sqrt(r)
    rows = []
    for rr in (eta, 1.0):
        z = al * rr
        row = []
        for f0, f1 in ((sp.j0, sp.j1), (sp.y0, sp.y1)):
            row.append(-w * w * f0(z) + 2.0 * al * f1(z) / rr)  # (x^2 - B) F - 2 F'/r at x = 0
        rows.append(row)
    return rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0]


def _shear_factor(w, eta):
    """k = 0 shear factor y1'(1)/B: J1(beta a) Y1(beta) - J1(beta) Y1(beta a)."""
    from scipy import special as sp

    return sp.j1(w * eta) * sp.y1(w) - sp.j1(w) * sp.y1(w * eta)


@functools.lru_cache(maxsize=64)
def _pipe_cutoffs(r: float, eta: float, w_limit: float):
    from scipy.optimize import brentq

    h = 1.0 - eta
    # both factors' roots are at least about pi / (1 - eta) apart (pi / (sqrt(r)(1 - eta))
    # for the radial one, away from its first, the ring frequency): 60 points per spacing
    step = math.pi * h / 60.0
    grid = np.arange(step, w_limit + 2 * step, step)
    out, why = [], []
    for name, f in (("shear", lambda w: _shear_factor(w, eta)),
                    ("dilatational", lambda w: _radial_factor(w, r, eta))):
        v = f(grid)
        for i in np.flatnonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0):
            root = brentq(f, grid[i], grid[i + 1], xtol=1e-15, rtol=8.9e-16)
            if root <= w_limit:
                out.append(root)
                why.append(name)
    idx = np.argsort(out, kind="stable")
    return np.asarray(out)[idx], tuple(np.asarray(why, dtype=object)[idx])


def pipe_cutoffs(r: float, eta: float, w_limit: float):
    """Exact cutoffs w = omega b / c_s of L(0,2), L(0,3), ... of a pipe up to ``w_limit``
    and the factor of each: at k = 0 the determinant factorises into the shear factor
    J1(beta a) Y1(beta b) - J1(beta b) Y1(beta a) = 0 and the 2x2 radial (dilatational)
    factor of the P field's sigma_rr at both surfaces (Gazis 1959)."""
    limit = 2.0 ** math.ceil(math.log2(max(float(w_limit), 1.0)))
    w, why = _pipe_cutoffs(float(r), float(eta), limit)
    keep = w <= w_limit
    return w[keep], tuple(v for v, k in zip(why, keep) if k)


@register_jitable
def _abs_minor(ci, cj, p):
    return abs(ci[p] * cj[p + 1]) + abs(cj[p] * ci[p + 1])


@register_jitable
def _perm4(c0, c1, c2, c3):
    """Permanent of the 4x4 of absolute values of the columns c0..c3 (as :func:`_det4`)."""
    return (_abs_minor(c0, c1, 0) * _abs_minor(c2, c3, 2) + _abs_minor(c0, c2, 0) * _abs_minor(c1, c3, 2)
            + _abs_minor(c0, c3, 0) * _abs_minor(c1, c2, 2) + _abs_minor(c1, c2, 0) * _abs_minor(c0, c3, 2)
            + _abs_minor(c1, c3, 0) * _abs_minor(c0, c2, 2) + _abs_minor(c2, c3, 0) * _abs_minor(c0, c1, 2))


#: Scale of the entries' term of the root-resolution bound (pipe_det_noise), in units of
#: the double epsilon. Calibrated against mpmath roots of the independent Gazis
#: determinant (thin walls eta 0.8-0.99, nu 0.3 and -0.9, 88 roots): the bound with 20
#: was 16-50x the actual error; 4 keeps it at least 3x above every error measured.
VALUE_ULPS = 4.0
#: Scale (units of the double epsilon) of the bound's A-and-B term, the roots' change
#: under one unit of rounding of A = r w^2 - x^2 and B = w^2 - x^2 (|D_A| (|r w^2| + x^2)
#: + |D_B| (w^2 + x^2)) / |x D_x|. Near a cutoff (k -> 0) it grows as 1 / k^2, and the
#: errors there exceed what one unit explains: the Bessel values near their zeros are
#: good to their table's absolute accuracy only, which the term stands for. Calibrated
#: against the independent Gazis oracle's roots just above the cutoffs (f / f_c - 1 =
#: 1e-8 to 1e-2; 9 pipes, nu -0.95 to 0.49, eta 0.1 to 0.85, 122 roots): every error is
#: at most a third of the bound (up to 9 times one unit of this term).
PIPE_L_AB_ULPS = 30.0


@numba.njit(cache=True)
def pipe_det_noise(x, w, r, tab, nu0):
    """(D, D_x, D_w) of :func:`pipe_det` at one point (D and D_x bit for bit, D_w to
    rounding) and the relative resolution in x at fixed w of a root there that the
    double-precision determinant gives: eps (VALUE_ULPS perm|M| + PIPE_L_AB_ULPS (|D_A|
    (|r w^2| + x^2) + |D_B| (w^2 + x^2))) / |x D_x|, from the same table values
    (combine_pipe_l_ab: D_A, D_B analytic). Thin walls and strongly negative Poisson
    ratios lose digits to cancellation between the rows of the two surfaces, roots next
    to a cutoff as 1 / k^2; the tracer resolves such roots again. Infinite where it
    cannot be formed (outside the table, or D_x = 0)."""
    a = tab[0, _HEADER, 0, 0]
    X = x * x
    u = w * w
    mA, tA, vA = pipe_values(r * u - X, tab)
    mB, tB, vB = pipe_values(u - X, tab)
    if mA < 0 or mB < 0:
        return math.nan, math.nan, math.nan, math.inf
    return noise_of_values(x, w, r, a, mA, tA, vA, mB, tB, vB, nu0, PIPE_L_AB_ULPS, PIPE_L_AB_ULPS)


@numba.njit(cache=True)
def noise_of_values(x, w, r, a, mA, tA, vA, mB, tB, vB, nu0, a_ulps, b_ulps):
    """(D, D_x, D_w, bound) of :func:`combine_pipe_l_ab` from the values of both pairs
    (the table's, or mpmath's rounded to double): the bound eps (VALUE_ULPS perm|M| +
    ``a_ulps`` |D_A| (|r w^2| + x^2) + ``b_ulps`` |D_B| (w^2 + x^2)) / |x D_x| of
    :func:`pipe_det_noise` (each field's weight standing for what its values are good
    to); infinite where it cannot be formed."""
    D, Dx, Dw, P, D_A, D_B = combine_pipe_l_ab(x, w, r, a, mA, tA, vA, mB, tB, vB, nu0)
    X = x * x
    u = w * w
    den = abs(x * Dx)
    n = VALUE_ULPS * abs(P) + a_ulps * abs(D_A) * (abs(r * u) + X) + b_ulps * abs(D_B) * (u + X)
    v = 2.220446049250313e-16 * n / den if den > 0.0 else math.inf
    return D, Dx, Dw, v if math.isfinite(v) else math.inf


@numba.njit(cache=True)
def pipe_root_noise(x, w, r, tab, nu0):
    """:func:`pipe_det_noise`'s resolution bound at each (x, w) (arrays)."""
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        out[i] = pipe_det_noise(x[i], w[i], r, tab, nu0)[3]
    return out
