"""Mode shapes, stresses and energy velocity of a pipe's L(0,n) and F(m,n).

Units: r in outer radii b, x = k b, w = omega b / c_s, shear modulus 1; the ansatz and
the stresses as in :mod:`pochhammer._shapes`. The fields are Gazis's (1959), each on a
radial function F of ``F'' + F'/r + (c - m^2/r^2) F = 0`` (c = A for P, B for SV, SH):

    P (F):   U = F',       V = -m F / r,     W = x F
    SV (G):  U = x G',     V = -m x G / r,   W = -B G
    SH (G):  U = m G / r,  V = -G',          W = 0

with F, G from the exponentially scaled pairs J_m(s r) / M_m(s), Y_m(s r) / M_m(s a)
(c = s^2 > 0; M_m Nicholson's modulus) or I_m(t r) / I_m(t), K_m(t r) / K_m(t a)
(c = -t^2 < 0), bounded across the wall at any frequency. Near B = 0 (|B| < 1) the SV
field of each function is replaced by [SV(G) -+ x SH(G)] / B (upper sign for the J/I
function, lower for Y/K): at B = 0 the SV field of r^(+-m) is +-x times its SH field, so
the plain columns would be nearly dependent there and the null vector ill-defined.
The coefficients are the null vector (SVD, columns normalised) of the traction matrix
(sigma_rr, sigma_rtheta, sigma_rz at r = a and b; L(0,n): sigma_rr, sigma_rz) at the
root; the profile is normalised as the solid rod's (the largest of |U|, |V|, |W| is 1
and positive). Where the tracer follows a pipe's F(m,n) on the wall's transfer matrix
(thin walls), the profile is the state that matrix carries across the wall instead
(:func:`pochhammer._pipe_thin.thin_fields`). F(1,1) near the origin, where every field
tends to one rigid motion and the double profile loses digits (c_e up to 1e-7 off c_g),
and any profile whose double traction residual exceeds PIPE_SHAPE_MP_ABOVE (L(0,1) at
the lowest frequencies), are computed in mpmath on the unscaled pairs, on the root
re-polished there (:func:`_at_root`).
"""

from __future__ import annotations

import math

import numpy as np

from ._shapes import _stresses, energy_ratio, null_vector, section_quadrature, to_floats

__all__ = ["pipe_mode_shape_dimensionless", "pipe_energy_velocity_dimensionless"]

#: |B| below which the SV fields are replaced by their divided combinations with SH.
DIVIDED_BELOW = 1.0
#: |c| below which a field's argument is taken as +-TINY_C (the pairs' limits at c = 0
#: are r^(+-m) and, for m = 0, 1 and ln r; the fields are continuous there).
TINY_C = 1e-10
#: Decimal digits of a pipe's F(1,1) profile near the origin (below the k b where the
#: tracer trusts the double 6x6, _tracer._f11_start) computed in mpmath: PIPE_SHAPE_DPS
#: plus F11_PIPE_DIGITS_PER_DECADE * log10(1 / k b), the digits the 6x6 loses there
#: (measured at k b 0.003-0.06: the stresses then agree with those at twice as many
#: extra digits to 1e-35; with none, to 2e-13 at k b = 0.003).
PIPE_SHAPE_DPS = 30
#: A profile computed in double precision whose surface traction exceeds this fraction of
#: its largest stress is computed again in mpmath (:func:`_at_root`; measured in double:
#: 1e-16 to 1e-13 but for L(0,1) at omega b / c_s below about 3e-5, 1e-7 to 4e-5, where
#: its Bessel arguments fall below TINY_C).
PIPE_SHAPE_MP_ABOVE = 1e-12


def _pair(m: int, c: float, eta: float, r: np.ndarray):
    """((F, F', F'') of the first function, (F, F', F'') of the second) at radii r."""
    from scipy import special as sp

    if abs(c) < TINY_C:
        c = math.copysign(TINY_C, c) if c != 0 else TINY_C
    s = math.sqrt(abs(c))
    z = s * r
    out = []
    if c > 0:
        for f, scale in ((sp.jv, math.hypot(sp.jv(m, s), sp.yv(m, s))),
                         (sp.yv, math.hypot(sp.jv(m, s * eta), sp.yv(m, s * eta)))):
            F = f(m, z) / scale
            Fp = s * (f(m - 1, z) / scale - m * F / z)
            out.append((F, Fp, -Fp / r - (c - m * m / (r * r)) * F))
        return out
    e1 = np.exp(s * (r - 1.0))
    den = sp.ive(m, s)
    F = sp.ive(m, z) / den * e1
    Fp = s * (sp.ive(m - 1, z) / den * e1 - m * F / z)
    out.append((F, Fp, -Fp / r - (c - m * m / (r * r)) * F))
    e2 = np.exp(-s * (r - eta))
    den = sp.kve(m, s * eta)
    F = sp.kve(m, z) / den * e2
    Fp = s * (-sp.kve(m - 1, z) / den * e2 - m * F / z)
    out.append((F, Fp, -Fp / r - (c - m * m / (r * r)) * F))
    return out


def _pair_mp(m: int, c, r):
    """:func:`_pair` in mpmath (r an object array of mpf; the working precision is
    mpmath's global one): the unscaled (J_m, Y_m) or (I_m, K_m), whose scale the null
    vector absorbs. (No overflow to guard against: c = 0 exactly alone is moved, by
    10^-dps.)"""
    import mpmath

    from ._mp_bessel import ik_n1_n, jy_n1_n

    ctx = mpmath.mp
    if c == 0:
        c = ctx.mpf(10) ** -ctx.dps
    s = ctx.sqrt(abs(c))
    pairs = [(jy_n1_n if c > 0 else ik_n1_n)(ctx, max(m, 1), s * rho) for rho in r]
    out = []
    for j in (0, 1):
        if m == 0:  # order -1 from order 1: J_-1 = -J_1, Y_-1 = -Y_1, I_-1 = I_1, K_-1 = K_1
            F = np.array([p[0][j] for p in pairs], dtype=object)
            below = np.array([p[1][j] for p in pairs], dtype=object) * (1 if c < 0 else -1)
        else:
            below = np.array([p[0][j] for p in pairs], dtype=object)
            F = np.array([p[1][j] for p in pairs], dtype=object)
        z = s * r
        Fp = s * ((-below if (c < 0 and j == 1) else below) - m * F / z)  # K' = -K_{m-1} - m K / z
        out.append((F, Fp, -Fp / r - (c - m * m / (r * r)) * F))
    return out


def _fields(kind: str, m: int, x: float, B: float, F, r):
    """(U, V, W, U', V', W', (U + mV)/r, (V + mU)/r, m W / r) of one field."""
    F0, F1, F2 = F
    if kind == "P":
        U, U1 = F1, F2
        V, V1 = -m * F0 / r, -m * (F1 / r - F0 / (r * r))
        W, W1 = x * F0, x * F1
    elif kind == "SV":
        U, U1 = x * F1, x * F2
        V, V1 = -m * x * F0 / r, -m * x * (F1 / r - F0 / (r * r))
        W, W1 = -B * F0, -B * F1
    else:  # SH
        U, U1 = m * F0 / r, m * (F1 / r - F0 / (r * r))
        V, V1 = -F1, -F2
        W, W1 = 0.0 * F0, 0.0 * F0
    return [U, V, W, U1, V1, W1, (U + m * V) / r, (V + m * U) / r, m * W / r]


def _columns(m: int, x: float, w: float, ratio: float, eta: float, r: np.ndarray):
    """The fields (each a list of nine arrays over r) that span the mode."""
    A = ratio * w * w - x * x
    B = w * w - x * x
    if r.dtype == object:
        pa, pb = _pair_mp(m, A, r), _pair_mp(m, B, r)
    else:
        pa, pb = _pair(m, A, eta, r), _pair(m, B, eta, r)
    cols = [_fields("P", m, x, B, pa[0], r), _fields("P", m, x, B, pa[1], r)]
    sv = [_fields("SV", m, x, B, pb[0], r), _fields("SV", m, x, B, pb[1], r)]
    if m == 0:
        return cols + sv
    sh = [_fields("SH", m, x, B, pb[0], r), _fields("SH", m, x, B, pb[1], r)]
    if abs(B) < DIVIDED_BELOW:
        Bd = B if abs(B) >= TINY_C else math.copysign(TINY_C, B) if B else TINY_C  # as in _pair
        sv = [[(a - sgn * x * b) / Bd for a, b in zip(sv[j], sh[j])] for j, sgn in ((0, 1.0), (1, -1.0))]
    return cols + sv + sh


def _combine(m, x, w, ratio, eta, r):
    """The mode's nine field arrays at radii r (the last two entries of r: eta and 1).
    A pipe whose F(m,n) the tracer follows on the wall's transfer matrix (a thin wall,
    :func:`pochhammer._tracer._thin_wall`) gets its profile from that form too
    (:func:`pochhammer._pipe_thin.thin_fields`): Gazis's fields lose digits across such a
    wall (c_e was 3e-9 off c_g for F(2,1) at eta = 0.99, 2 kHz)."""
    from ._tracer import _thin_wall

    lam = 1.0 / ratio - 2.0
    rows = ("rr", "rz") if m == 0 else ("rr", "rt", "rz")
    if m >= 1 and r.dtype != object and _thin_wall(ratio, m, eta):  # (mpmath: never thin, _needs_mp)
        from ._pipe_thin import thin_fields

        return thin_fields(m, x, w, ratio, eta, r), lam, rows
    cols = _columns(m, x, w, ratio, eta, r)
    st = [_stresses(f, m, x, lam) for f in cols]
    M = [[s[row][k] for s in st] for k in (-2, -1) for row in rows]
    coef = null_vector(M, r.dtype == object)
    return [sum(c * f[i] for c, f in zip(coef, cols)) for i in range(9)], lam, rows


def _traction_residual(st, rows):
    """The largest traction on either surface (the last two radii) over the largest
    stress: 0 for an exact root, a check of the profile."""
    trac = max(abs(st[row][k]) for row in rows for k in (-2, -1))
    smax = max(float(np.max(np.abs(v))) for v in st.values())
    return float(trac / smax) if smax else 0.0


def _needs_mp(m: int, x: float, ratio: float, eta: float) -> bool:
    """F(1,1) of Gazis's 6x6 below the k b where the tracer trusts it in double precision
    (_tracer._f11_start)."""
    if m != 1:
        return False
    from ._tracer import _f11_start, _thin_wall

    return not _thin_wall(ratio, 1, eta) and x < _f11_start(ratio, eta)[0][-1]


def _at_root(inner, m, x, w, ratio, eta, r):
    """``inner(m, x, w, ratio, eta, r)`` (whose last output is the traction residual) in
    double precision or, for F(1,1) near the origin (:func:`_needs_mp`) and for any
    profile whose double traction residual exceeds PIPE_SHAPE_MP_ABOVE, in mpmath at
    PIPE_SHAPE_DPS + 12 log10(1 / x) digits on the root re-polished in x there (the
    profile is as sensitive to how exactly (x, w) is a root as its null vector is
    ill-conditioned); ``inner`` then gets and returns mpmath numbers."""
    if not _needs_mp(m, x, ratio, eta):
        out = inner(m, x, w, ratio, eta, r)
        if out[-1] <= PIPE_SHAPE_MP_ABOVE:
            return out
    import mpmath

    from ._shapes import _exact
    from ._tracer import F11_PIPE_DIGITS_PER_DECADE

    dps = PIPE_SHAPE_DPS + int(F11_PIPE_DIGITS_PER_DECADE * max(0.0, math.log10(1.0 / x)))
    with mpmath.workdps(dps):
        xm, wm, rm, _, rr = _exact(m, x, w, ratio, r, eta)
        return inner(m, xm, wm, rm, mpmath.mpf(eta), rr)


def pipe_mode_shape_dimensionless(m: int, x: float, w: float, ratio: float, eta: float, r):
    """(U, V, W), the six stresses and the surface traction residual (the largest
    traction on either surface over the largest stress) of a pipe's L(0,n) (m = 0) or
    F(m,n) at the root (x, w), on radii r (outer radii)."""
    rr = np.concatenate([np.asarray(r, dtype=float), [eta, 1.0]])
    (U, V, W), st, trac = _at_root(_shape, m, x, w, ratio, eta, rr)
    return [to_floats(U), to_floats(V), to_floats(W)], {k: to_floats(v) for k, v in st.items()}, float(trac)


def _shape(m, x, w, ratio, eta, rr):
    f, lam, rows = _combine(m, x, w, ratio, eta, rr)
    st = _stresses(f, m, x, lam)
    U, V, W = f[0][:-2], f[1][:-2], f[2][:-2]
    comp = np.concatenate([U, V, W])
    big = comp[int(np.argmax(np.abs(comp)))] if comp.size else 1.0
    return ([U / big, V / big, W / big], {k: v[:-2] / big for k, v in st.items()},
            _traction_residual(st, rows))


def pipe_energy_velocity_dimensionless(m: int, x: float, w: float, ratio: float, eta: float,
                                       points: int | None = None):
    """c_e / c_s = P / (T + V) of a pipe's L(0,n) or F(m,n) by Gauss-Legendre quadrature
    over the wall, T / V, and the profile's traction residual (as for the mode shape)."""
    r, wt = section_quadrature(x, w, eta, points)

    def inner(m, x, w, ratio, eta, rr):
        f, lam, rows = _combine(m, x, w, ratio, eta, rr)
        ce, tv = energy_ratio([v[:-2] for v in f], m, x, w, lam, wt)
        return ce, tv, _traction_residual(_stresses(f, m, x, lam), rows)

    ce, tv, trac = _at_root(inner, m, x, w, ratio, eta, np.concatenate([r, [eta, 1.0]]))
    return float(ce), float(tv), float(trac)
