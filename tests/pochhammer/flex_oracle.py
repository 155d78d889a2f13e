"""An mpmath oracle for the flexural modes F(m,n) of a solid rod, written apart from the tracer.

The tracer uses a closed-form, cancellation-free 3x3 in the entire functions g_m. This
oracle builds the frequency equation the long way, from the definitions only:

* the three potentials' displacement fields (P: u = grad phi; SV: curl curl (psi e_z);
  SH: curl (chi e_z)) on the radial function F(r) = J_m(c^(1/2) r) / c^(m/2), evaluated
  with mpmath's complex Bessel functions (c < 0 is J of an imaginary argument);
* F'' from Bessel's equation; the stresses from Hooke's law in cylindrical coordinates,
  sigma_rr = lambda Delta + 2 mu U', sigma_rtheta = mu (V' - V/r - m U/r),
  sigma_rz / i = mu (x U + W'), with Delta = U' + (U + m V)/r - x W;
* the plain determinant of (P, SV, SH) in the rows (sigma_rr, sigma_rtheta, sigma_rz/i) at
  r = b, divided by B = Omega^2 - x^2 (the plain form vanishes on the whole line c = c_s,
  Pao & Mindlin 1960).

Units: x = k b, w = omega b / c_s, r = (c_s/c_p)^2. Roots at fixed w are found by a
sign-change scan in double precision of the same construction (SciPy's complex ``jve``,
columns scaled by positive factors) refined by bisection in mpmath.
"""

import mpmath
import numpy as np
from mp_oracle import _bisect  # the tests' own bisection (not the tracer's)
from scipy import special

DPS = 40


def _fields(m, c, Bess, deriv, sqrt):
    """(F, F', F'') at r = 1 for F = J_m(sqrt(c) r) / sqrt(c)^m."""
    s = sqrt(c)
    F = Bess(m, s) / s ** m
    F1 = deriv(m, s) * s / s ** m          # dF/dr
    F2 = -F1 - (c - m * m) * F             # Bessel's equation at r = 1
    return F, F1, F2


def _tractions(m, x, w, r, Fa, Fb):
    """3x3 plain traction matrix (rows sigma_rr, sigma_rtheta, sigma_rz/i; / mu)."""
    lam = 1 / r - 2
    B = w * w - x * x
    cols = []
    F, F1, F2 = Fa
    G, G1, G2 = Fb
    # (U, U', V, V', W, W') of each field at r = 1
    P = (F1, F2, -m * F, -m * (F1 - F), x * F, x * F1)
    SV = (x * G1, x * G2, -m * x * G, -m * x * (G1 - G), -B * G, -B * G1)
    SH = (m * G, m * (G1 - G), -G1, -G2, 0 * G, 0 * G)
    for U, U1, V, V1, W, W1 in (P, SV, SH):
        delta = U1 + (U + m * V) - x * W
        cols.append((lam * delta + 2 * U1, V1 - V - m * U, x * U + W1))
    return [[cols[j][i] for j in range(3)] for i in range(3)]


def _det3(M):
    return (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1])
            - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
            + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))


def det_mp(m, x, w, r):
    """The oracle's determinant (real mpf): plain (P, SV, SH) determinant / B."""
    x, w, r = mpmath.mpf(x), mpmath.mpf(w), mpmath.mpf(r)
    A = r * w * w - x * x
    B = w * w - x * x

    def bes(n, z):
        return mpmath.besselj(n, z)

    def der(n, z):
        return mpmath.besselj(n, z, derivative=1)

    sq = lambda c: mpmath.sqrt(mpmath.mpc(c))  # noqa: E731
    Fa = _fields(m, A, bes, der, sq)
    Fb = _fields(m, B, bes, der, sq)
    D = _det3(_tractions(m, x, w, r, Fa, Fb)) / B
    return mpmath.re(D)


def det_scan(m, x, w, r):
    """The same construction in double precision (complex SciPy), scaled by positive
    factors so its sign can be scanned at any size; x and w broadcast."""
    x = np.asarray(x, dtype=float)
    A = (r * w * w - x * x).astype(complex)
    B = (w * w - x * x).astype(complex)

    def bes(n, z):
        return special.jve(n, z)

    def der(n, z):
        return 0.5 * (special.jve(n - 1, z) - special.jve(n + 1, z))

    # jve's scale exp(-|Im z|) is positive and common to a column; for c < 0,
    # J_m(i s) / (i s)^m = I_m(s) / s^m, so every entry is real
    Fa = _fields(m, A, bes, der, np.sqrt)
    Fb = _fields(m, B, bes, der, np.sqrt)
    return (_det3(_tractions(m, x, w, r, Fa, Fb)) / B.real).real


def roots_at_w(m, r, w, *, x_max=None, points=40_000, dps=DPS):
    """Every root x of F(m,n) at fixed w, ascending (mpf), by scan and mpmath bisection.

    The scan reaches ``x_max`` (default: 1.2 w / c_R-floor or the Euler-Bernoulli
    estimate, whichever is larger, + 1). Points exactly on B = 0 are avoided.
    """
    nu = (1 - 2 * r) / (2 * (1 - r))
    c0 = np.sqrt(2 * (1 + nu))
    if x_max is None:
        x_max = max(w / 0.5, 2.5 * np.sqrt(2 * w / c0)) + 1.0
    x = np.linspace(1e-6, x_max, points)
    x = x[np.abs(x - w) > 1e-9 * w]
    d = np.sign(det_scan(m, x, w, r))
    out = []
    with mpmath.workdps(dps):
        f = lambda t: det_mp(m, t, w, r)  # noqa: E731
        tol = mpmath.mpf(10) ** (-dps + 6)
        for i in np.flatnonzero(d[:-1] * d[1:] < 0):
            a, b = mpmath.mpf(x[i]), mpmath.mpf(x[i + 1])
            out.append(_bisect(f, a, b, f(a), tol))
    return out


def count_w_at_x(m, r, x, w_max, points=40_000):
    """How many roots D(x, w) = 0 have 0 < w < w_max at fixed x (sign changes of the scan
    in w; the point w = x, where the oracle's division by B is 0/0, is stepped over)."""
    ws = np.linspace(1e-4 * x * x, w_max, points)
    ws = ws[np.abs(ws - x) > 1e-7 * x]
    d = np.sign(det_scan(m, np.full(ws.shape, x), ws, r))
    return int(np.sum(d[:-1] * d[1:] < 0))


def root_near(m, x0, w, r, dps=50):
    """The oracle's F(m,n) root within 1e-4 (relative) of x0 at fixed w: a sign change
    there, refined by mpmath's bracketing Illinois iteration, then checked at 1e-30
    (an AssertionError if either check fails)."""
    with mpmath.workdps(dps):
        f = lambda t: det_mp(m, t, w, r)  # noqa: E731
        a, b = mpmath.mpf(x0) * (1 - mpmath.mpf(10) ** -4), mpmath.mpf(x0) * (1 + mpmath.mpf(10) ** -4)
        assert f(a) * f(b) < 0, (m, x0, w)
        x = mpmath.findroot(f, (a, b), solver="illinois", verify=False)
        h = x * mpmath.mpf(10) ** -30
        assert f(x - h) * f(x + h) < 0, (m, x0, w)
        return x
