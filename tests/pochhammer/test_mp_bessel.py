"""Y_n, K_n (and J_n, I_n from the same series) against mpmath's own besselj, bessely,
besseli and besselk (which take the limit of the non-integer formula: no shared code),
evaluated at 20 more digits."""

import mpmath
import pytest

from pochhammer._mp_bessel import g_set, ik_n, ik_n1_n, jy_n, jy_n1_n

Z = [1e-8, 0.01, 0.3, 1.0, 2.404825557695773, 3.8317059702075125, 7.3, 13.0, 18.9, 33.0, 61.0, 79.0,
     150.0]  # K beyond 80 and Y beyond 300: mpmath's own


@pytest.mark.parametrize("dps", [20, 35, 60])
@pytest.mark.parametrize("n", [0, 1, 2, 5, 11])
def test_series_equal_mpmaths_functions(dps, n):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    tol = ctx.mpf(10) ** (3 - dps)
    for z in Z:
        z = ctx.mpf(z)
        J, Y = jy_n(ctx, n, z)
        In, K = ik_n(ctx, n, z)
        with ctx.workdps(dps + 20):
            rJ, rY = ctx.besselj(n, z), ctx.bessely(n, z)
            rI, rK = ctx.besseli(n, z), ctx.besselk(n, z)
            modulus = ctx.hypot(rJ, rY)  # J, Y oscillate: error on their common scale
            assert abs(J - rJ) <= tol * modulus and abs(Y - rY) <= tol * modulus, (n, z)
            assert abs(In - rI) <= tol * rI and abs(K - rK) <= tol * rK, (n, z)


@pytest.mark.parametrize("dps", [20, 35, 60])
@pytest.mark.parametrize("n", [1, 2, 5, 11])
def test_orders_n_minus_1_and_n_from_one_series_equal_mpmaths(dps, n):
    ctx = mpmath.MPContext()
    ctx.dps = dps
    tol = ctx.mpf(10) ** (3 - dps)
    for z in Z + [300.5, 420.0]:  # beyond SERIES_Z_MAX_*: mpmath's own, both orders
        z = ctx.mpf(z)
        jy = jy_n1_n(ctx, n, z)
        ik = ik_n1_n(ctx, n, z)
        for order, (J, Y), (In, K) in zip((n - 1, n), jy, ik):
            with ctx.workdps(dps + 20):
                rJ, rY = ctx.besselj(order, z), ctx.bessely(order, z)
                rI, rK = ctx.besseli(order, z), ctx.besselk(order, z)
                modulus = ctx.hypot(rJ, rY)
                assert abs(J - rJ) <= tol * modulus and abs(Y - rY) <= tol * modulus, (order, z)
                assert abs(In - rI) <= tol * rI and abs(K - rK) <= tol * rK, (order, z)


def test_the_context_precision_is_the_result_precision():
    """The result is rounded to the caller's precision and the context's is unchanged."""
    ctx = mpmath.MPContext()
    ctx.dps = 30
    prec = ctx.prec
    J, Y = jy_n(ctx, 3, ctx.mpf(5))
    assert ctx.prec == prec
    assert J._mpf_ == (+J)._mpf_ and Y._mpf_ == (+Y)._mpf_


@pytest.mark.parametrize("n,z,match", [(-1, 1.0, "n=-1"), (1.5, 1.0, "n=1.5"), (1, 0.0, "z=0"),
                                       (1, -2.0, "z=-2")])
def test_bad_input_is_refused(n, z, match):
    ctx = mpmath.MPContext()
    with pytest.raises(ValueError, match=match):
        jy_n(ctx, n, z)


@pytest.mark.parametrize("n,z,match", [(0, 1.0, "n=0"), (2.5, 1.0, "n=2.5"), (1, -1.0, "z=-1")])
def test_two_orders_refuse_bad_input(n, z, match):
    ctx = mpmath.MPContext()
    with pytest.raises(ValueError, match=match):
        ik_n1_n(ctx, n, z)


@pytest.mark.parametrize("dps", [20, 35, 60])
@pytest.mark.parametrize("n", [0, 1, 3, 10])
def test_g_set_equals_mpmaths_functions(dps, n):
    """g_n, g_{n+1}, g_{n+2} (J_k(s) / s^k for z = s^2 >= 0, I_k(s) / s^k below) from one
    series, against mpmath's besselj and besseli; J's error on the envelope's scale
    sqrt(J^2 + Y^2) / s^k, since J oscillates."""
    ctx = mpmath.MPContext()
    ctx.dps = dps
    tol = ctx.mpf(10) ** (3 - dps)
    for z in [0.0, 1e-30, 1e-8, 0.3, 14.68, 37.5, 400.0, 4000.0, 8.9e4, 1e5,
              -1e-8, -0.5, -30.0, -900.0, -8000.0, 1e5 * -1]:
        got = g_set(ctx, n, z)
        with ctx.workdps(dps + 20):
            zz = ctx.mpf(z)
            for k, g in zip((n, n + 1, n + 2), got):
                if zz == 0:
                    ref = 1 / (ctx.mpf(2) ** k * ctx.factorial(k))
                    scale = ref
                elif zz > 0:
                    s = ctx.sqrt(zz)
                    ref = ctx.besselj(k, s) / s ** k
                    scale = ctx.hypot(ctx.besselj(k, s), ctx.bessely(k, s)) / s ** k
                else:
                    s = ctx.sqrt(-zz)
                    ref = scale = ctx.besseli(k, s) / s ** k
                assert abs(g - ref) <= tol * scale, (n, k, z)
