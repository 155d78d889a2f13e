"""Mode shapes, stresses and energy velocity of the solid rod's L(0,n), T(0,n), F(m,n).

Displacements are built from the potentials of the frequency equation (Pochhammer 1876;
Pao & Mindlin 1960 for F(m,n)), in units where r is in rod radii, x = k a, w = omega a/c_s
and the shear modulus is 1. With the ansatz

    u_r = U(r) cos m theta,  u_theta = V(r) sin m theta,  u_z = i W(r) cos m theta
    (times exp(i(k z - omega t)); for T(0,n), u_theta = V(r))

U, V, W are real. The fields, on F = r^m g_m(A r^2) and G = r^m g_m(B r^2)
(g_n(z) = J_n(s)/s^n, the entire functions of :mod:`pochhammer._flexural`):

    P   (dilatational):   U = F',                V = -m F / r,          W = x F
    Q = (SV - x SH) / B:  U = -x r^{m+1} g_{m+1}(B r^2) = V,           W = -G       (m >= 1)
    SH  (m >= 1):         U = m G / r,           V = -G',               W = 0
    SV / B (m = 0):       U = -x r g_1(B r^2),   V = 0,                 W = -g_0(B r^2)
    torsion (T(0,n)):     V = r g_1(B r^2)

Every r-power with a negative exponent comes with a factor m(m-1) or m that vanishes
where it would be singular, so the profiles are regular on the axis. The coefficients
of the fields are the null vector (SVD) of the traction matrix at r = 1 at the root.
Stresses (Hooke's law, cylindrical coordinates):

    Delta = U' + (U + m V)/r - x W
    sigma_rr = l Delta + 2 U',  sigma_thetatheta = l Delta + 2 (U + m V)/r,  sigma_zz = l Delta - 2 x W
    sigma_rtheta = V' - (V + m U)/r,  sigma_rz = i (x U + W'),  sigma_thetaz = i (x V - m W / r)

(l = lambda/mu). The energy velocity is the time-averaged axial power flux over the
stored energy, both by Gauss-Legendre quadrature over the section (Biot 1957; B. A.
Auld, Acoustic Fields and Waves in Solids, ch. 10): for every propagating mode of this
lossless guide it equals the group velocity d omega / d k.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ._flexural import g_set_numpy, mp_g_set

__all__ = ["ModeShape", "mode_shape_dimensionless", "energy_velocity_dimensionless"]


def _pw(r, k):
    """r**k for k >= 0; for k < 0 only called where the coefficient is nonzero and r > 0."""
    if k >= 0:
        return r ** k
    return np.array([v ** k if v > 0 else math.inf for v in r], dtype=r.dtype)


def _g_mp(z, m):
    """Unscaled g_m, g_{m+1}, g_{m+2} in mpmath over an object array of mpf."""
    import mpmath

    vals = [mp_g_set(mpmath.mp, v, m) for v in z]
    return tuple(np.array([v[j] for v in vals], dtype=object) for j in range(3))


def _field(kind: str, m: int, x, c, r: np.ndarray, s_col: float):
    """(U, V, W, U', V', W', (U + mV)/r, (V + mU)/r, m W / r) of one field at radii r.

    ``c`` is A or B; the g-values carry the column's scale exp(-s_col) (s_col =
    sqrt(-c) for c < 0), so every column stays bounded at any frequency. With ``r`` an
    object array of mpmath numbers everything is computed in mpmath, unscaled.
    """
    if r.dtype == object:
        g0, g1, g2 = _g_mp(c * r * r, m)
    else:
        g0, g1, g2, smod = g_set_numpy(c * r * r, m)
        fix = np.exp(smod - s_col)  # from exp(-s r) (g_set's own scale) to exp(-s)
        g0, g1, g2 = g0 * fix, g1 * fix, g2 * fix
    z = r * 0

    def t(coef, k, g):  # coef r^k g, skipping terms whose coefficient is zero
        return coef * _pw(r, k) * g if coef != 0 else z

    if kind == "P":
        U = t(m, m - 1, g0) - t(c, m + 1, g1)
        V = -t(m, m - 1, g0)
        W = x * t(1.0, m, g0)
        U1 = t(m * (m - 1), m - 2, g0) - t((2 * m + 1) * c, m, g1) + t(c * c, m + 2, g2)
        V1 = -t(m * (m - 1), m - 2, g0) + t(m * c, m, g1)
        W1 = x * U
        UmV = t(m * (1 - m), m - 2, g0) - t(c, m, g1)
        VmU = t(m * (m - 1), m - 2, g0) - t(m * c, m, g1)
        mW = x * t(m, m - 1, g0)
    elif kind == "Q":
        U = -x * t(1.0, m + 1, g1)
        V = U
        W = -t(1.0, m, g0)
        U1 = -x * (t(m + 1, m, g1) - t(c, m + 2, g2))
        V1 = U1
        W1 = -(t(m, m - 1, g0) - t(c, m + 1, g1))
        UmV = -x * t(1 + m, m, g1)
        VmU = UmV
        mW = -t(m, m - 1, g0)
    elif kind == "SH":
        U = t(m, m - 1, g0)
        V = -(t(m, m - 1, g0) - t(c, m + 1, g1))
        W = z
        U1 = t(m * (m - 1), m - 2, g0) - t(m * c, m, g1)
        V1 = -(t(m * (m - 1), m - 2, g0) - t((2 * m + 1) * c, m, g1) + t(c * c, m + 2, g2))
        W1 = z
        UmV = t(m * (1 - m), m - 2, g0) + t(m * c, m, g1)
        VmU = t(m * (m - 1), m - 2, g0) + t(c, m, g1)
        mW = z
    elif kind == "SVL":  # m = 0
        U = -x * r * g1
        V = z
        W = -g0
        U1 = -x * (g1 - c * r * r * g2)
        V1 = z
        W1 = c * r * g1
        UmV = -x * g1
        VmU = z
        mW = z
    else:  # "T": torsion, m = 0
        U = z
        V = r * g1
        W = z
        U1 = z
        V1 = g1 - c * r * r * g2
        W1 = z
        UmV = z
        VmU = g1
        mW = z
    return U, V, W, U1, V1, W1, UmV, VmU, mW


def _columns(family: str, m: int):
    if family == "longitudinal":
        return ("P", "SVL"), (0, 2)          # rows sigma_rr, sigma_rz
    if family == "torsional":
        return ("T",), (1,)                  # row sigma_rtheta
    return ("P", "Q", "SH"), (0, 1, 2)


def _stresses(f, m, x, lam):
    U, V, W, U1, V1, W1, UmV, VmU, mW = f
    delta = U1 + UmV - x * W
    return {"rr": lam * delta + 2 * U1, "tt": lam * delta + 2 * UmV, "zz": lam * delta - 2 * x * W,
            "rt": V1 - VmU, "rz": x * U + W1, "tz": x * V - mW}


_ROW = ("rr", "rt", "rz")


#: Decimal digits of the mode shapes computed in mpmath (F(1,1) near the origin, where
#: its P and SH fields nearly cancel in double precision): SHAPE_DPS plus
#: 8 log10(1 / k a), since the shape and its energies lose up to twice the determinant's
#: 4 log10(1 / k a) digits.
SHAPE_DPS = 30


def _exact(m, x, w, ratio, r, eta=0.0):
    """(x, w, ratio, lam, r) in mpmath for the exact path: x re-polished at the current
    digits (near the origin the shape is sensitive to how exactly (x, w) is a root: its
    null vector is ill-conditioned there); ``eta``: a pipe's radius ratio. Call inside
    ``mpmath.workdps(dps)``."""
    import mpmath

    from ._tracer import mp_determinant

    xm, wm, rm = (mpmath.mpf(v) for v in (x, w, ratio))
    for _ in range(30):
        D, Dx, _ = mp_determinant(xm, wm, rm, mpmath.mp, m, eta)
        step = D / Dx
        xm -= step
        if abs(step) < mpmath.mpf(10) ** (10 - mpmath.mp.dps) * xm:
            break
    return xm, wm, rm, 1 / rm - 2, np.array([mpmath.mpf(float(v)) for v in r], dtype=object)


def _at_root(inner, family, m, x, w, ratio, r, *extra):
    """``inner(family, m, x, w, ratio, lam, r, *extra)`` in double precision, or, for
    F(1,1) near the origin (:func:`_needs_mp`), in mpmath at SHAPE_DPS + 8 log10(1/x)
    digits on the re-polished root (``inner`` then returns mpmath numbers)."""
    if not _needs_mp(family, m, x, ratio):
        return inner(family, m, x, w, ratio, 1.0 / ratio - 2.0, r, *extra)
    import mpmath

    with mpmath.workdps(SHAPE_DPS + int(8 * max(0.0, math.log10(1.0 / x)))):
        return inner(family, m, *_exact(m, x, w, ratio, r), *extra)


def _combine(family, m, x, w, lam, r, ratio):
    """The mode's (U, V, W, derivatives...) at radii r: null vector of the traction matrix
    (in mpmath if ``r`` is an object array of mpf)."""
    kinds, rows = _columns(family, m)
    A = ratio * w * w - x * x
    B = w * w - x * x
    mp = isinstance(r, np.ndarray) and r.dtype == object
    c = {k: A if k == "P" else B for k in kinds}  # each field's Bessel argument
    scale = {k: 0.0 if mp or c[k] >= 0 else math.sqrt(-c[k]) for k in kinds}
    one = r[:1] * 0 + 1
    M = [[None] * len(kinds) for _ in rows]
    for j, k in enumerate(kinds):
        s = _stresses(_field(k, m, x, c[k], one, scale[k]), m, x, lam)
        for i, row in enumerate(rows):
            M[i][j] = s[_ROW[row]][0]
    coef = null_vector(M, mp)
    fields = [_field(k, m, x, c[k], r, scale[k]) for k in kinds]
    return [sum(c * f[i] for c, f in zip(coef, fields)) for i in range(9)]


def null_vector(M, mp: bool):
    """Coefficients of the null vector of the traction matrix M (a list of rows): the
    right singular vector of its smallest singular value, with M's columns normalised
    first (the fields' scales differ by orders of magnitude); in mpmath if ``mp``."""
    if mp:
        import mpmath

        Mm = mpmath.matrix(M)
        norm = [mpmath.sqrt(sum(Mm[i, j] ** 2 for i in range(Mm.rows))) or 1 for j in range(Mm.cols)]
        for j in range(Mm.cols):
            for i in range(Mm.rows):
                Mm[i, j] /= norm[j]
        _, _, vt = mpmath.svd_r(Mm)
        return [vt[vt.rows - 1, j] / norm[j] for j in range(Mm.cols)]
    M = np.array(M, dtype=float)
    norm = np.linalg.norm(M, axis=0)
    norm[norm == 0] = 1.0
    _, _, vt = np.linalg.svd(M / norm)
    return vt[-1] / norm


def _needs_mp(family, m, x, ratio):
    """F(1,1) below the k a where the double determinant is trusted (_tracer._f11_start)."""
    if family != "flexural" or m != 1:
        return False
    from ._tracer import _f11_start

    return x < _f11_start(ratio)[0][-1]


def to_floats(a) -> np.ndarray:
    """``a`` as a float array: the exact paths return object arrays of mpmath numbers."""
    a = np.asarray(a)
    return np.array([float(v) for v in a]) if a.dtype == object else a.astype(float, copy=False)


def mode_shape_dimensionless(family, m, x, w, ratio, r):
    """(U, V, W) and the six stresses (shear modulus 1) at radii r (in rod radii),
    normalised so that the largest of |U|, |V|, |W| over r is 1 and positive, and the
    surface traction relative to the largest stress."""
    r = np.concatenate([np.asarray(r, dtype=float), [1.0]])
    (U, V, W), st, trac = _at_root(_shape, family, m, x, w, ratio, r)
    return [to_floats(U), to_floats(V), to_floats(W)], {k: to_floats(v) for k, v in st.items()}, float(trac)


def _shape(family, m, x, w, ratio, lam, r):
    """mode_shape_dimensionless on radii r whose last entry is 1 (the surface)."""
    f = _combine(family, m, x, w, lam, r, ratio)
    s = _stresses(f, m, x, lam)
    U, V, W = f[0][:-1], f[1][:-1], f[2][:-1]
    comp = np.concatenate([U, V, W])
    big = comp[int(np.argmax([abs(v) for v in comp]))]
    _, rows = _columns(family, m)
    trac = max(abs(s[_ROW[i]][-1]) for i in rows)
    smax = max(max(abs(v) for v in a) for a in s.values())
    return ([v / big for v in (U, V, W)], {k: v[:-1] / big for k, v in s.items()},
            trac / smax if smax else 0.0)


@lru_cache(maxsize=64)
def gauss01(n: int):
    """Gauss-Legendre nodes and weights on [0, 1] (read-only; computing them cost more
    than the fields they integrate)."""
    t, wt = np.polynomial.legendre.leggauss(n)
    r, w = 0.5 * (t + 1.0), 0.5 * wt
    r.setflags(write=False)
    w.setflags(write=False)
    return r, w


def section_quadrature(x, w, eta: float = 0.0, points: int | None = None):
    """Nodes r (in outer radii) across the section [eta, 1] and weights of r dr, for the
    integrals of a mode's fields at a root (x, w): ``points`` defaults to 40 + 2 (x + w),
    since the fields are entire in r with at most about (x + w) / pi oscillations, so
    Gauss-Legendre is exact to rounding."""
    n = int(points if points is not None else 40 + 2 * (x + w))
    r01, wt01 = gauss01(n)
    r = eta + (1.0 - eta) * r01
    return r, (1.0 - eta) * wt01 * r


def energy_velocity_dimensionless(family, m, x, w, ratio, *, points: int | None = None):
    """c_e / c_s = P / (T + V) by Gauss-Legendre quadrature (:func:`section_quadrature`),
    and T / V."""
    r, wt = section_quadrature(x, w, points=points)
    ce, tv = _at_root(_energies, family, m, x, w, ratio, r, wt)
    return float(ce), float(tv)


def _energies(family, m, x, w, ratio, lam, r, wt):
    return energy_ratio(_combine(family, m, x, w, lam, r, ratio), m, x, w, lam, wt)


def energy_ratio(f, m, x, w, lam, wt):
    """(P / (T + V), T / V) of the fields f = (U, V, W, U', V', W', (U + mV)/r,
    (V + mU)/r, m W / r) at quadrature nodes with weights ``wt`` (of r dr)."""
    U, V, W, U1, V1, W1, UmV, VmU, mW = f
    s = _stresses(f, m, x, lam)
    # the angular factors (2 pi for m = 0, pi for every term when m >= 1) cancel in c_e
    power = 0.5 * w * np.sum(wt * (U * s["rz"] + V * s["tz"] - W * s["zz"]))
    kinetic = 0.25 * w * w * np.sum(wt * (U * U + V * V + W * W))
    delta = U1 + UmV - x * W
    strain = (lam * delta * delta + 2 * (U1 * U1 + UmV * UmV + (x * W) ** 2)
              + s["rz"] ** 2 + s["rt"] ** 2 + s["tz"] ** 2)
    potential = 0.25 * np.sum(wt * strain)
    return power / (kinetic + potential), kinetic / potential


@dataclass(frozen=True)
class ModeShape:
    """Displacement and stress profiles of one mode over the radius (SI units).

    With the mode's factor ``exp(i(k z - omega t))``:
    ``u_r = u_r(r) cos(m theta)``, ``u_theta = u_theta(r) sin(m theta)`` (T(0,n):
    no theta dependence), ``u_z = i u_z(r) cos(m theta)``; the stresses follow the same
    pattern (``sigma_rtheta``, ``sigma_thetaz`` with ``sin``, the others with ``cos``;
    ``sigma_rz`` and ``sigma_thetaz`` carry the factor i). All profiles are real.

    Normalisation: the largest of |u_r|, |u_theta|, |u_z| over r is 1 m and positive;
    stresses in Pa for that amplitude (scale both linearly).

    Attributes
    ----------
    r : ndarray
        Radius, m.
    u_r, u_theta, u_z : ndarray
        Displacement amplitudes, m.
    sigma_rr, sigma_rtheta, sigma_rz, sigma_thetatheta, sigma_zz, sigma_thetaz : ndarray
        Stress amplitudes, Pa.
    label : str
    frequency : float
        Hz.
    wavenumber : float
        rad/m.
    traction_residual : float
        Largest surface traction at r = a relative to the largest stress in the section
        (0 for an exact root; a check of the profile).
    """

    r: np.ndarray
    u_r: np.ndarray
    u_theta: np.ndarray
    u_z: np.ndarray
    sigma_rr: np.ndarray
    sigma_rtheta: np.ndarray
    sigma_rz: np.ndarray
    sigma_thetatheta: np.ndarray
    sigma_zz: np.ndarray
    sigma_thetaz: np.ndarray
    label: str
    frequency: float
    wavenumber: float
    traction_residual: float

    def to_dict(self) -> dict:
        """Plain-Python form (JSON-ready)."""
        keys = ("r", "u_r", "u_theta", "u_z", "sigma_rr", "sigma_rtheta", "sigma_rz",
                "sigma_thetatheta", "sigma_zz", "sigma_thetaz")
        return {"label": self.label, "frequency_hz": self.frequency,
                "wavenumber_rad_m": self.wavenumber, "traction_residual": self.traction_residual,
                **{k + ("_m" if k == "r" or k.startswith("u") else "_pa"): getattr(self, k).tolist()
                   for k in keys}}

    def plot(self, ax=None):
        """Plot the displacement profiles (and, on a second axis, the stresses).

        ``ax``: a sequence of two matplotlib Axes, or None for a new figure. Returns the
        lines drawn."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(1, 2, figsize=(9, 3.4))
        a0, a1 = ax
        rr = self.r * 1e3
        lines = []
        for name, v, style in (("$u_r$", self.u_r, "-"), (r"$u_\theta$", self.u_theta, "--"),
                               ("$u_z$ (× i)", self.u_z, ":")):
            lines += a0.plot(rr, v, style, label=name)
        a0.set_xlabel("r (mm)")
        a0.set_ylabel("displacement (normalised)")
        a0.set_title(f"{self.label}, {self.frequency / 1e3:.4g} kHz")
        a0.legend(fontsize=8)
        for name in ("rr", "rtheta", "rz", "thetatheta", "zz", "thetaz"):
            sym = name.replace("theta", r"\theta ")
            lines += a1.plot(rr, getattr(self, "sigma_" + name) / 1e9, label=rf"$\sigma_{{{sym}}}$")
        a1.set_xlabel("r (mm)")
        a1.set_ylabel("stress (GPa per m of displacement)")
        a1.legend(fontsize=7, ncol=2)
        for a in ax:
            a.grid(alpha=0.3)
        return lines
