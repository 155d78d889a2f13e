"""The determinant: its entire, scaled form against Eq. (1) as printed, in mpmath."""

import math

import mpmath
import numpy as np
import pytest
from oracles import eq1_complex, r_of

from pochhammer import PAPER_ROD, determinant
from pochhammer._bessel_table import bessel_table, table_eval
from pochhammer._determinant import bessel_set_numpy, scaled_determinant
from pochhammer._kernels import FORM_GENERAL, det_rod

#: Agreement of the double-precision determinant with mpmath, relative to its rounding
#: scale (below): about 100 units of round-off of the inputs of the polynomial factors.
DET_RTOL = 2e-14


def _rounding_scale(x, w, r):
    """(w^2 + x^2)^2 times the Bessel products: the size that round-off of A = r w^2 - x^2
    and B = w^2 - x^2 (computed from w^2 and x^2) propagates into the bracket."""
    f = [bessel_set_numpy(z) for z in (r * w * w - x * x, w * w - x * x)]
    return (w * w + x * x) ** 2 * (abs(f[0][1] * f[1][1]) + abs(f[0][0] * f[1][1])
                                   + abs(f[0][1] * f[1][0]))

# alpha^2, beta^2 both > 0, mixed, both < 0 (beta = 0 has its own test below)
POINTS = [(0.5, 1.0), (2.0, 1.5), (3.0, 10.0), (40.0, 30.0), (10.0, 60.0), (95.0, 100.0)]


def _terms_scale(x, w, r):
    """Size of the largest term of the (scaled) bracket: what cancellation is measured by."""
    f = [bessel_set_numpy(z) for z in (r * w * w - x * x, w * w - x * x)]
    A, B, X = r * w * w - x * x, w * w - x * x, x * x
    return max(abs(2 * A * (B + X) * f[0][1] * f[1][1]), abs((B - X) ** 2 * f[0][0] * f[1][1]),
               abs(4 * X * A * f[0][1] * f[1][0]))


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.499])
@pytest.mark.parametrize("x,w", POINTS)
def test_scaled_form_equals_eq1_over_q_times_scale(nu, x, w):
    r = r_of(nu)
    D, _, _, logscale = scaled_determinant(x, w, r)
    val, p, q = eq1_complex(x, w, r)
    with mpmath.workdps(40):
        ref = val / q * mpmath.exp(-mpmath.mpf(float(logscale)))
        assert abs(ref.imag) < 1e-25 * max(1.0, abs(ref.real))  # real for real (k, omega)
        assert abs(float(ref.real) - float(D)) <= DET_RTOL * _rounding_scale(x, w, r)


def test_no_spurious_root_at_shear_speed():
    r = r_of(0.3)
    for w in [1.0, 5.0, 20.0, 80.0]:
        val, _, _ = eq1_complex(w, w, r)  # phase speed c_s exactly: beta = 0
        assert abs(val) < 1e-30  # Eq. (1) as printed vanishes ...
        assert abs(scaled_determinant(w, w, r)[0]) > 1e-6 * _terms_scale(w, w, r)  # ours not


def test_no_spurious_root_at_dilatational_speed():
    nu = 0.3
    r = r_of(nu)
    for w in [1.0, 5.0, 20.0]:
        x = w * math.sqrt(r)  # alpha = 0
        assert abs(scaled_determinant(x, w, r)[0]) > 1e-6 * _terms_scale(x, w, r)


def test_finite_at_large_frequency_radius_products():
    x = np.array([1e3, 5e3, 2e4])
    D, Dx, Dw, _ = scaled_determinant(x, 0.9 * x, r_of(0.3))
    assert np.all(np.isfinite(D)) and np.all(np.isfinite(Dx)) and np.all(np.isfinite(Dw))


def test_partials_match_central_differences():
    r = r_of(0.3)
    rng = np.random.default_rng(1)
    for x, w in rng.uniform(0.1, 30, size=(20, 2)):
        h = 1e-6
        _, Dx, Dw, s0 = scaled_determinant(x, w, r)
        # difference the unscaled function: the scale factor depends on (x, w) too
        f = lambda xx, ww: (lambda d: d[0] * math.exp(d[3] - s0))(scaled_determinant(xx, ww, r))  # noqa: E731
        fx = (f(x + h, w) - f(x - h, w)) / (2 * h)
        fw = (f(x, w + h) - f(x, w - h)) / (2 * h)
        scale = _terms_scale(x, w, r) * (1 + x + w)
        assert abs(fx - Dx) <= 1e-6 * scale
        assert abs(fw - Dw) <= 1e-6 * scale


def test_public_determinant_broadcasts_in_si_units():
    k = np.linspace(1.0, 500.0, 7)[:, None]
    om = 2 * np.pi * np.linspace(1e3, 4e5, 5)[None, :]
    D = determinant(PAPER_ROD, k, om)
    assert D.shape == (7, 5)
    ref = scaled_determinant(k * PAPER_ROD.radius, om * PAPER_ROD.radius / PAPER_ROD.c_s,
                             PAPER_ROD.speed_ratio_squared)[0]
    np.testing.assert_array_equal(D, ref)


#: Chebyshev tables against mpmath, relative to the envelope s^-(m+1/2) of f_m.
TABLE_TOL = 3e-14


@pytest.mark.parametrize("s", [0.0, 1e-4, 0.7, 2.0, 3.3, 17.9, 64.0, 149.5])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_bessel_table_matches_mpmath(s, sign):
    tab = bessel_table(200.0)
    got = table_eval(sign * s * s, tab)
    with mpmath.workdps(40):
        sm = mpmath.mpf(s)
        if sign > 0:
            ref = [mpmath.besselj(m, sm) / sm ** m if s else mpmath.mpf(1) / [1, 2, 8][m]
                   for m in range(3)]
        else:
            e = mpmath.exp(-sm)
            ref = [mpmath.besseli(m, sm) / sm ** m * e if s else mpmath.mpf(1) / [1, 2, 8][m]
                   for m in range(3)]
    for m in range(3):
        env = max(1.0, s) ** -(m + 0.5)
        assert abs(got[m] - float(ref[m])) <= TABLE_TOL * env


def test_compiled_determinant_matches_mpmath():
    r = r_of(0.3)
    tab = bessel_table(200.0)
    rng = np.random.default_rng(2)
    for x, w in rng.uniform(0.0, 90.0, size=(40, 2)):
        got = det_rod(x, w, r, FORM_GENERAL, tab)
        val, p, q = eq1_complex(x, w, r)
        logscale = scaled_determinant(x, w, r)[3]
        with mpmath.workdps(40):
            ref = float((val / q * mpmath.exp(-mpmath.mpf(float(logscale)))).real)
        assert abs(got[0] - ref) <= DET_RTOL * _rounding_scale(x, w, r)
