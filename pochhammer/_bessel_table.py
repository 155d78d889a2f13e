"""Piecewise Chebyshev tables of the scaled Bessel set, for the compiled tracer.

Numba cannot call SciPy's Bessel functions from a cached kernel (a ctypes pointer is a
dynamic global), so the kernel evaluates Chebyshev interpolants whose coefficients are
computed here from :func:`scipy.special` and passed in as an array. On pieces of width
``PIECE_WIDTH`` in ``s`` with ``CHEB_DEGREE`` the interpolation error is far below
double rounding (the Chebyshev remainder bound is ``2 (h/2)^(n+1) / (n+1)!`` times
the size of the (n+1)-th derivative, which is <= 1 for these functions); what remains
is SciPy's own accuracy, checked against mpmath in the tests.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._determinant import bessel_set_numpy
from ._flexural import g_set_numpy

__all__ = ["PIECE_WIDTH", "CHEB_DEGREE", "bessel_table", "table_eval", "clenshaw8", "cheb_nodes", "cheb_put",
           "table_frame"]

#: Width of one Chebyshev piece in the Bessel argument s (dimensionless).
PIECE_WIDTH = 2.0
#: Polynomial degree on each piece.
CHEB_DEGREE = 18

_CACHE: dict[tuple, np.ndarray] = {}


def cheb_nodes(n: int):
    """Chebyshev points t_k of the first kind on [-1, 1] and the matrix B with
    coefficients c = f(t) @ B.T of the interpolant sum_j c_j T_j (c_0 already halved)."""
    k = np.arange(n)
    t = np.cos(np.pi * (k + 0.5) / n)
    # c_j = (2/n) sum_k f(t_k) cos(pi j (k + 1/2) / n), with c_0 halved
    basis = np.cos(np.pi * np.outer(np.arange(n), k + 0.5) / n) * (2.0 / n)
    basis[0] *= 0.5
    return t, basis


def cheb_put(tab, kind, piece, vals, basis, n_funcs, deriv_scale=None):
    """Chebyshev coefficients of the functions ``vals`` (one row of node values each) into
    ``tab[kind, j, piece]``; with ``deriv_scale``, those of their derivatives (times the
    scale, the derivative's top coefficient 0) into ``tab[kind, n_funcs + j, piece]``."""
    from numpy.polynomial import chebyshev as C

    n = basis.shape[0]
    for j, v in enumerate(vals):
        cf = np.asarray(v, dtype=float) @ basis.T
        tab[kind, j, piece] = cf
        if deriv_scale is not None:
            tab[kind, n_funcs + j, piece, :n - 1] = C.chebder(cf) * deriv_scale
            tab[kind, n_funcs + j, piece, n - 1] = 0.0


def table_frame(n_funcs: int, pieces: int):
    """An empty pipe-style table (2 kinds, n_funcs functions, their derivatives, then a
    header slot; ``pieces`` pieces), its Chebyshev nodes t, and ``put(kind, piece, vals,
    deriv_scale)`` filling one piece by :func:`cheb_put`."""
    n = CHEB_DEGREE + 1
    t, basis = cheb_nodes(n)
    tab = np.zeros((2, 2 * n_funcs + 1, pieces, n))

    def put(kind, piece, vals, deriv_scale):
        cheb_put(tab, kind, piece, vals, basis, n_funcs, deriv_scale)

    return tab, t, put


def bessel_table(s_max: float, order: int = 0) -> np.ndarray:
    """Coefficients covering ``0 <= s <= s_max``: shape (2, 3, pieces, degree + 1).

    Axis 0 is the oscillatory set (J) and the modified, scaled set (I); axis 1 is
    g_m, g_{m+1}, g_{m+2} for ``order`` m (for m = 0 the longitudinal set f0, f1, f2).
    Tables are cached by order and piece count, rounded up to a power of two.
    """
    pieces = max(8, 1 << math.ceil(math.log2(max(s_max, 1.0) / PIECE_WIDTH + 1)))
    if (order, pieces) not in _CACHE:
        n = CHEB_DEGREE + 1
        t, basis = cheb_nodes(n)
        left = np.arange(pieces)[:, None] * PIECE_WIDTH
        s = left + 0.5 * PIECE_WIDTH * (t[None, :] + 1.0)
        tab = np.empty((2, 3, pieces, n))
        for kind, sign in enumerate((1.0, -1.0)):
            z = sign * s * s
            vals = bessel_set_numpy(z)[:3] if order == 0 else g_set_numpy(z, order)[:3]
            for m in range(3):
                tab[kind, m] = vals[m] @ basis.T
        _CACHE[(order, pieces)] = tab
    return _CACHE[(order, pieces)]


# fastmath "contract" only: the compiler may fuse t2 * b1 - b2 into one rounded
# multiply-add where the CPU has it (a quarter faster, and no less accurate); no other
# reassociation is allowed, so the recurrence stays Clenshaw's.
@numba.njit(cache=True, fastmath={"contract"})
def _clenshaw(c, t):
    b1 = 0.0
    b2 = 0.0
    t2 = 2.0 * t
    for j in range(c.shape[0] - 1, 0, -1):
        b1, b2 = t2 * b1 - b2 + c[j], b1
    return t * b1 - b2 + c[0]


# The same recurrence for the eight series f .. f + 7 of one table piece at once: the
# eight are independent, so interleaving them lets the CPU overlap their multiply-adds
# (one Clenshaw sum is a chain of dependent ones), at half the time of eight calls of
# _clenshaw; each series' arithmetic is _clenshaw's, so the values are bit for bit its.
@numba.njit(cache=True, fastmath={"contract"})
def clenshaw8(tab, kind, f, i, t):
    """The Chebyshev sums of tab[kind, f + q, i] (q = 0..7) at t, as eight _clenshaw calls."""
    c0, c1, c2, c3 = tab[kind, f, i], tab[kind, f + 1, i], tab[kind, f + 2, i], tab[kind, f + 3, i]
    c4, c5, c6, c7 = tab[kind, f + 4, i], tab[kind, f + 5, i], tab[kind, f + 6, i], tab[kind, f + 7, i]
    t2 = 2.0 * t
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = 0.0
    b0 = b1 = b2 = b3 = b4 = b5 = b6 = b7 = 0.0
    for j in range(c0.shape[0] - 1, 0, -1):
        a0, b0 = t2 * a0 - b0 + c0[j], a0
        a1, b1 = t2 * a1 - b1 + c1[j], a1
        a2, b2 = t2 * a2 - b2 + c2[j], a2
        a3, b3 = t2 * a3 - b3 + c3[j], a3
        a4, b4 = t2 * a4 - b4 + c4[j], a4
        a5, b5 = t2 * a5 - b5 + c5[j], a5
        a6, b6 = t2 * a6 - b6 + c6[j], a6
        a7, b7 = t2 * a7 - b7 + c7[j], a7
    return (t * a0 - b0 + c0[0], t * a1 - b1 + c1[0], t * a2 - b2 + c2[0], t * a3 - b3 + c3[0],
            t * a4 - b4 + c4[0], t * a5 - b5 + c5[0], t * a6 - b6 + c6[0], t * a7 - b7 + c7[0])


@numba.njit(cache=True)
def table_eval(z, tab):
    """``(f0, f1, f2, s_mod)`` at real ``z`` from a table; NaN outside its range."""
    if z >= 0.0:
        kind = 0
        s = math.sqrt(z)
        smod = 0.0
    else:
        kind = 1
        s = math.sqrt(-z)
        smod = s
    i = int(s / PIECE_WIDTH)
    if i >= tab.shape[2]:
        return math.nan, math.nan, math.nan, smod
    t = 2.0 * (s - i * PIECE_WIDTH) / PIECE_WIDTH - 1.0
    f0 = _clenshaw(tab[kind, 0, i], t)
    f1 = _clenshaw(tab[kind, 1, i], t)
    f2 = _clenshaw(tab[kind, 2, i], t)
    return f0, f1, f2, smod
