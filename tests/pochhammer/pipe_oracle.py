"""An oracle for L(0,n) of a pipe, written apart from the tracer.

Gazis's (1959) frequency equation as printed: the 4x4 of the tractions (sigma_rr, sigma_rz)
at r = eta and r = 1 of the four fields P(J0), P(Y0), SV(J0), SV(Y0), with (I0, K0) in
place of (J0, Y0) where alpha^2 or beta^2 is negative. It shares nothing with the tracer:
no fundamental basis, no Chebyshev tables, no Numba. Its determinant is real but changes
sign (or vanishes) on the lines A = 0 and B = 0, where its basis changes; roots are
therefore sought in the open x-intervals between those lines. Double precision (SciPy)
for the scan, mpmath for the refinement.

Fields (dimensionless: radius in outer radii, x = k b, w = omega b / c_s, c_s = 1):
    P  : u_r = F'(r),      u_z = x F(r)             (F'' + F'/r + A F = 0)
    SV : u_r = x G'(r),    u_z = -B G(r)            (G'' + G'/r + B G = 0)
tractions / mu: sigma_rr = l (u_r' + u_r / r - x u_z) + 2 u_r',  sigma_rz = x u_r + u_z'
(u_z carrying the factor i), l = 1/r_material - 2.
"""

import math

import mpmath
import numpy as np
from oracles import secant_start
from scipy import special


def _radial(kind, s, rr, mod):
    """(F, F', F'') at radius rr of J0/Y0 (mod False, argument s rr) or I0/K0 (mod True)."""
    z = s * rr
    if not mod:
        f0 = special.j0(z) if kind == 0 else special.y0(z)
        f1 = special.j1(z) if kind == 0 else special.y1(z)
        F, Fp = f0, -s * f1
        Fpp = -s * s * f0 - Fp / rr
    else:
        # scaled: I0 by e^{-s}, K0 by e^{s eta}: same factor for a whole column
        if kind == 0:
            F, Fp = special.i0e(z) * np.exp(z - s), s * special.i1e(z) * np.exp(z - s)
        else:
            F, Fp = special.k0e(z) * np.exp(-z + s * _ETA[0]), -s * special.k1e(z) * np.exp(-z + s * _ETA[0])
        Fpp = s * s * F - Fp / rr
    return F, Fp, Fpp


_ETA = [0.0]


def _rows(ur, urp, urpp, uz, uzp, rr, x, lam):
    """(sigma_rr, sigma_rz) from u_r, u_r', u_r'', u_z, u_z' (u_z'' unused)."""
    s_rr = lam * (urp + ur / rr - x * uz) + 2.0 * urp
    s_rz = x * ur + uzp
    return s_rr, s_rz


def gazis_matrix(x, w, ratio, eta):
    """The 4x4 (double precision): rows sigma_rr(eta), sigma_rz(eta), sigma_rr(1), sigma_rz(1)."""
    _ETA[0] = eta
    lam = 1.0 / ratio - 2.0
    A = ratio * w * w - x * x
    B = w * w - x * x
    M = np.empty((4, 4))
    col = 0
    for field, c in (("P", A), ("SV", B)):
        s = math.sqrt(abs(c))
        mod = c < 0
        for kind in (0, 1):
            for i, rr in enumerate((eta, 1.0)):
                F, Fp, Fpp = _radial(kind, s, rr, mod)
                if field == "P":
                    ur, urp, urpp, uz, uzp = Fp, Fpp, None, x * F, x * Fp
                else:
                    ur, urp, urpp, uz, uzp = x * Fp, x * Fpp, None, -B * F, -B * Fp
                M[2 * i:2 * i + 2, col] = _rows(ur, urp, urpp, uz, uzp, rr, x, lam)
            col += 1
    return M


def gazis_det(x, w, ratio, eta):
    return float(np.linalg.det(gazis_matrix(x, w, ratio, eta)))


def _mp_radial(kind, s, rr, mod):
    z = s * rr
    if not mod:
        f0 = mpmath.besselj(0, z) if kind == 0 else mpmath.bessely(0, z)
        f1 = mpmath.besselj(1, z) if kind == 0 else mpmath.bessely(1, z)
        F, Fp = f0, -s * f1
        return F, Fp, -s * s * f0 - Fp / rr
    if kind == 0:
        F, Fp = mpmath.besseli(0, z), s * mpmath.besseli(1, z)
    else:
        F, Fp = mpmath.besselk(0, z), -s * mpmath.besselk(1, z)
    return F, Fp, s * s * F - Fp / rr


def mp_gazis_det(x, w, ratio, eta, dps=40):
    """The same determinant in mpmath at ``dps`` digits (unscaled)."""
    with mpmath.workdps(dps):
        x, w, ratio, eta = (mpmath.mpf(v) for v in (x, w, ratio, eta))
        lam = 1 / ratio - 2
        A = ratio * w * w - x * x
        B = w * w - x * x
        M = mpmath.matrix(4, 4)
        col = 0
        for field, c in (("P", A), ("SV", B)):
            s = mpmath.sqrt(abs(c))
            for kind in (0, 1):
                for i, rr in enumerate((eta, mpmath.mpf(1))):
                    F, Fp, Fpp = _mp_radial(kind, s, rr, c < 0)
                    if field == "P":
                        ur, urp, uz, uzp = Fp, Fpp, x * F, x * Fp
                    else:
                        ur, urp, uz, uzp = x * Fp, x * Fpp, -B * F, -B * Fp
                    M[2 * i, col] = lam * (urp + ur / rr - x * uz) + 2 * urp
                    M[2 * i + 1, col] = x * ur + uzp
                col += 1
        return mpmath.det(M)


def mp_root_near(x0, w, ratio, eta, dps=40):
    """The oracle's root in x at fixed w nearest x0 (mpmath secant from x0), as a float."""
    with mpmath.workdps(dps):
        return float(mpmath.findroot(lambda x: mp_gazis_det(x, w, ratio, eta, dps), secant_start(x0),
                                     tol=mpmath.mpf(10) ** (-2 * dps // 3)))


def mp_root_checked(x0, w, ratio, eta):
    """:func:`mp_root_near` where its secant at 50 and 80 digits agrees (None where it does
    not, or does not converge: it left for another root)."""
    try:
        a = mp_root_near(x0, w, ratio, eta, dps=50)
        b = mp_root_near(x0, w, ratio, eta, dps=80)
    except ValueError:
        return None
    return a if abs(a - b) <= 1e-15 * abs(b) else None


def scan_between_lines(det, w, ratio, x_max, points):
    """Every real x in (0, x_max) with det(x) = 0 at fixed w: sign changes of a scan in
    each open interval between the lines A = 0 (x = w sqrt(ratio)) and B = 0 (x = w),
    where the printed determinants change form, refined by bisection."""
    from scipy.optimize import brentq

    breaks = sorted({0.0, w * math.sqrt(ratio), w, x_max})
    out = []
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        if hi - lo < 1e-9:
            continue
        pad = 1e-7 * max(1.0, hi)
        xs = np.linspace(lo + pad, hi - pad, max(50, int(points * (hi - lo) / x_max)))
        d = np.array([det(x) for x in xs])
        for i in np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0):
            out.append(brentq(det, xs[i], xs[i + 1], xtol=1e-14, rtol=1e-14))
    return np.array(out)


def scan_roots(w, ratio, eta, x_max, points=20_000):
    """Every real x in (0, x_max) with D = 0 at fixed w (see :func:`scan_between_lines`)."""
    return scan_between_lines(lambda x: gazis_det(x, w, ratio, eta), w, ratio, x_max, points)


def mp_k0_radial_factor(w, ratio, eta, dps=30):
    """k = 0 radial (dilatational) factor of Gazis's equation: the 2x2 of sigma_rr of P(J0),
    P(Y0) at eta and 1 (x = 0 decouples it), in mpmath."""
    with mpmath.workdps(dps):
        w, ratio, eta = mpmath.mpf(w), mpmath.mpf(ratio), mpmath.mpf(eta)
        lam = 1 / ratio - 2
        s = w * mpmath.sqrt(ratio)
        rows = []
        for rr in (eta, mpmath.mpf(1)):
            row = []
            for kind in (0, 1):
                F, Fp, Fpp = _mp_radial(kind, s, rr, False)
                row.append(lam * (Fpp + Fp / rr) + 2 * Fpp)
            rows.append(row)
        return rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0]
