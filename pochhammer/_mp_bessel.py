"""Bessel functions of integer order n >= 0 and of the second kind, Y_n and K_n, with
J_n and I_n from the same series, in mpmath for real z > 0.

mpmath's ``bessely`` and ``besselk`` at integer order take the limit of the formula for
non-integer order (0.5-9 ms each at 35 digits), and the pipe's mpmath polish needs eight
of them per determinant. The power series of DLMF 10.8.1 and 10.31.1,

    Y_n(z) = -(z/2)^-n / pi  sum_{k<n} (n-k-1)!/k! (z^2/4)^k  +  (2/pi) ln(z/2) J_n(z)
             - (z/2)^n / pi  sum_k [psi(k+1) + psi(n+k+1)] (-z^2/4)^k / (k! (n+k)!),
    K_n(z) = (z/2)^-n / 2  sum_{k<n} (n-k-1)!/k! (-z^2/4)^k  +  (-1)^(n+1) ln(z/2) I_n(z)
             + (-1)^n (z/2)^n / 2  sum_k [psi(k+1) + psi(n+k+1)] (z^2/4)^k / (k! (n+k)!),

summed in fixed point (Python integers) cost about a hundredth of that (up to
z = SERIES_Z_MAX_K, SERIES_Z_MAX_Y; mpmath's own functions beyond). J_n (I_n) is
(z/2)^n times the same series without the digamma factor. The alternating sums of Y
cancel to about e^-z of their largest term, K's to about e^-2z, so they are summed with
that many more bits (GUARD_BITS on top).

References
----------
NIST Digital Library of Mathematical Functions, 10.8.1, 10.25.2, 10.31.1.
"""

from __future__ import annotations

import math

__all__ = ["jy_n", "ik_n", "jy_n1_n", "ik_n1_n", "g_set"]

#: Bits summed beyond the context's precision and the series' cancellation.
GUARD_BITS = 20
#: Beyond these z the series' cancellation costs more than mpmath's own functions, which
#: switch to their asymptotic expansions there (measured at 35 digits: K_1 at z = 100,
#: 0.6 ms by the series against 0.5 ms; Y_1 at 400, 3.0 against 3.2 ms): mpmath's then.
SERIES_Z_MAX_Y = 300.0
SERIES_Z_MAX_K = 80.0


def _series(n: int, q_fixed: int, sign: int, wp: int, below: bool = False):
    """Fixed-point (scaled by 2^wp) sums S0 = sum_k s^k / (k! (n+k)!) and
    S1 = sum_k (H_k + H_{n+k}) s^k / (k! (n+k)!), s = sign * z^2 / 4; with ``below``
    also those of order n - 1, whose terms are (n + k) times order n's (so one loop
    serves both): (S0, S1, S0', S1')."""
    one = 1 << wp
    term = one // math.factorial(n)
    s0 = term
    h_k, h_nk = 0, sum(one // j for j in range(1, n + 1))
    s1 = h_nk * term >> wp
    if below:
        b0 = term * n
        b1 = (h_nk - one // n) * b0 >> wp
    k = 0
    while True:
        k += 1
        term = (term * q_fixed >> wp) // (k * (n + k))
        if sign < 0:
            term = -term
        h_k += one // k
        inv = one // (n + k)
        h_nk += inv
        s0 += term
        s1 += (h_k + h_nk) * term >> wp
        if below:
            tb = term * (n + k)
            b0 += tb
            b1 += (h_k + h_nk - inv) * tb >> wp
        if term == 0 or (k * (n + k) > (q_fixed >> wp) and abs(term) * (k + n + 2) * (n + k if below else 1) < 2):
            return (s0, s1, b0, b1) if below else (s0, s1)


def _finite(n: int, q_fixed: int, sign: int, wp: int) -> int:
    """Fixed-point sum_{k<n} (n-k-1)!/k! (sign z^2/4)^k."""
    one = 1 << wp
    total, power = 0, one
    for k in range(n):
        total += math.factorial(n - k - 1) * power // math.factorial(k)
        power = power * q_fixed >> wp
        if sign < 0:
            power = -power
    return total


def _pair(ctx, n: int, z, modified: bool, below: bool = False):
    """(first kind, second kind) of order n at z; with ``below`` ((order n - 1), (order
    n)) from one series, n >= 1."""
    from mpmath.libmp import from_man_exp, to_fixed  # mpmath loads when first needed

    if n < (1 if below else 0) or int(n) != n:
        raise ValueError(f"n={n!r} must be an integer >= {1 if below else 0}")
    z = ctx.convert(z)
    if not z > 0:
        raise ValueError(f"z={z} must be real and > 0")
    n = int(n)
    zf = float(z)
    if zf > (SERIES_Z_MAX_K if modified else SERIES_Z_MAX_Y):
        f1, f2 = (ctx.besseli, ctx.besselk) if modified else (ctx.besselj, ctx.bessely)
        if below:
            return (f1(n - 1, z), f2(n - 1, z)), (f1(n, z), f2(n, z))
        return f1(n, z), f2(n, z)
    # the series start at 1 / n! (fixed point): log2(n!) bits for their relative precision
    wp = (ctx.prec + GUARD_BITS + int((2.9 if modified else 1.5) * zf)
          + int(math.lgamma(n + 1) / math.log(2.0)) + 1)
    with ctx.workprec(wp):
        h = z / 2
        q_fixed = to_fixed((h * h)._mpf_, wp)
        lg = ctx.ln(h)
        # Y: the infinite series in -z^2/4; K: in +z^2/4. The finite sums the other way.
        sums = _series(n, q_fixed, 1 if modified else -1, wp, below)
        hn = h ** n
        orders = [(n, sums[0], sums[1], hn)]
        if below:
            orders.insert(0, (n - 1, sums[2], sums[3], hn / h))
        out = []
        for order, s0, s1, hp in orders:
            fin = _finite(order, q_fixed, -1 if modified else 1, wp)
            S0 = ctx.make_mpf(from_man_exp(s0, -wp))
            S1 = ctx.make_mpf(from_man_exp(s1, -wp))
            F = ctx.make_mpf(from_man_exp(fin, -wp))
            first = hp * S0  # J or I of this order
            psi_sum = S1 - 2 * ctx.euler * S0
            if modified:
                sgn = -1 if order % 2 else 1
                second = F / (2 * hp) - sgn * lg * first + sgn * hp * psi_sum / 2
            else:
                second = (-F / hp + 2 * lg * first - hp * psi_sum) / ctx.pi
            out.append((first, second))
    out = [(+f, +g) for f, g in out]  # rounded to the caller's precision
    return (out[0], out[1]) if below else out[0]


def jy_n(ctx, n: int, z):
    """(J_n(z), Y_n(z)) at the precision of the mpmath context ``ctx``; integer n >= 0,
    real z > 0."""
    return _pair(ctx, n, z, False)


def ik_n(ctx, n: int, z):
    """(I_n(z), K_n(z)) at the precision of the mpmath context ``ctx``; integer n >= 0,
    real z > 0."""
    return _pair(ctx, n, z, True)


def jy_n1_n(ctx, n: int, z):
    """((J_{n-1}(z), Y_{n-1}(z)), (J_n(z), Y_n(z))) from one series: integer n >= 1,
    real z > 0 (about 1.3 times the cost of one order)."""
    return _pair(ctx, n, z, False, True)


def ik_n1_n(ctx, n: int, z):
    """((I_{n-1}(z), K_{n-1}(z)), (I_n(z), K_n(z))) from one series: integer n >= 1,
    real z > 0."""
    return _pair(ctx, n, z, True, True)


#: Beyond this |z| (= s^2) :func:`g_set` takes mpmath's own functions: the series'
#: cancellation (1.44 s bits for z > 0) then costs more than their asymptotic expansions.
G_SERIES_Z_MAX = 300.0 ** 2


def g_set(ctx, n: int, z):
    """(g_n, g_{n+1}, g_{n+2}) at real z in the precision of ``ctx``, with the entire
    functions g_n(z) = J_n(s) / s^n (z = s^2 >= 0), I_n(s) / s^n (z = -s^2 < 0),
    g_n(0) = 1 / (2^n n!): the solid rod's Bessel set. All three from one power series,
    g_n(z) = sum_k (-z/4)^k / (2^n k! (n+k)!) (DLMF 10.2.2, 10.25.2), whose terms give
    g_{n+1}'s and g_{n+2}'s on division by 2 (n+1+k) and 4 (n+1+k) (n+2+k), summed in
    fixed point with 1.5 s bits more for the cancellation of the alternating sum
    (z > 0). mpmath's own functions beyond G_SERIES_Z_MAX."""
    from mpmath.libmp import from_man_exp, to_fixed

    n = int(n)
    if n < 0:
        raise ValueError(f"n={n!r} must be an integer >= 0")
    z = ctx.convert(z)
    zf = float(z)
    if abs(zf) > G_SERIES_Z_MAX:
        s_ = ctx.sqrt(abs(z))
        f = ctx.besselj if zf > 0 else ctx.besseli
        return tuple(f(k, s_) / s_ ** k for k in (n, n + 1, n + 2))
    wp = ctx.prec + GUARD_BITS + (int(1.5 * math.sqrt(zf)) if zf > 0 else 0) + 2 * n + 8
    one = 1 << wp
    q = to_fixed((abs(z) / 4)._mpf_, wp) if zf != 0.0 else 0
    term = one // math.factorial(n)
    s0, s1, s2 = term, term // (n + 1), term // ((n + 1) * (n + 2))
    k = 0
    while term != 0:
        k += 1
        term = (term * q >> wp) // (k * (n + k))
        if zf > 0:
            term = -term
        s0 += term
        s1 += term // (n + 1 + k)
        s2 += term // ((n + 1 + k) * (n + 2 + k))
    return tuple(ctx.make_mpf(from_man_exp(v, -wp - n - j)) for j, v in enumerate((s0, s1, s2)))
