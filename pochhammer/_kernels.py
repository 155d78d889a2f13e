"""Compiled (Numba) core of the tracer: the determinant of each family, and the
continuation and root queries of :mod:`pochhammer._continuation` compiled for each.

Numba links every function a kernel calls into the kernel's machine code, so one kernel
that dispatched on the form at run time would compile, cache and load every family's
determinant (the pipe's 6x6 tripled the first use's compile time of a solid rod's
L(0,n)). Instead :func:`family` gives, per family of forms, its own copies of the
:data:`pochhammer._continuation.GENERIC` functions, with ``det3`` bound to that family's
determinant; each is compiled on its first call and cached under its own name.
Every kernel keeps the signature ``(..., r, form, tab, ...)``: the form still selects
the case within a family (nu = 0, the order m).
"""

from __future__ import annotations

import types

import math

import numba
import numpy as np

from . import _continuation as C
from ._bessel_table import table_eval
from ._continuation import (STATUS_CAPACITY, STATUS_OK, STATUS_RUNAWAY,  # noqa: F401 (re-exported)
                            STATUS_STEP_UNDERFLOW, _backward_error, _hermite, order_by_query)
from ._determinant import combine, combine_ab, combine_nu0, combine_nu0_ab, term_sum, term_sum_nu0
from ._flexural import combine_flexural, combine_flexural_ab, flexural_entries
from ._pipe_flexural import pipe_f_det
from ._pipe_longitudinal import pipe_det, pipe_det_noise
from ._pipe_thin import thin_det

FORM_GENERAL = 0  # the bracket of Eq. (1) as in _determinant.combine
FORM_NU0 = 1      # nu = 0: the plane-wave factor removed (_determinant.combine_nu0)
#: F(m,n) of the solid rod (_flexural.combine_flexural) is form FORM_FLEXURAL + m, with a
#: table of g_m, g_{m+1}, g_{m+2} (one integer carries both, so every kernel keeps its
#: signature).
FORM_FLEXURAL = 16
#: L(0,n) of a pipe (_pipe_longitudinal.pipe_det), with the pipe's own table (which
#: carries its radius ratio).
FORM_PIPE_L = 8
FORM_PIPE_L_NU0 = 9  # the same at nu = 0, its plane-wave factor removed
#: F(m,n) of a pipe (_pipe_flexural.pipe_f_det) is form FORM_PIPE_F + m, with the pipe's
#: F(m,n) table (which carries its radius ratio and m).
FORM_PIPE_F = 64
#: F(m,n) of a thin pipe (_pipe_thin.thin_det, eta >= THIN_WALL_ETA) is form
#: FORM_PIPE_THIN + m, with a table that carries eta and m.
FORM_PIPE_THIN = 256
#: The forms with the nu = 0 plane-wave line divided out (the tracer adds it exactly).
NU0_FORMS = (FORM_NU0, FORM_PIPE_L_NU0)

_combine = numba.njit(cache=True)(combine)
_combine_nu0 = numba.njit(cache=True)(combine_nu0)
_combine_flexural = numba.njit(cache=True)(combine_flexural)
_term_sum = numba.njit(cache=True)(term_sum)
_term_sum_nu0 = numba.njit(cache=True)(term_sum_nu0)


@numba.njit(cache=True)
def det_rod(x, w, r, form, tab):
    """A solid rod's scaled determinant and partials (D, D_x, D_w) at one point: L(0,n)
    (FORM_GENERAL, FORM_NU0) and F(m,n) (FORM_FLEXURAL + m)."""
    X = x * x
    f0a, f1a, f2a, _ = table_eval(r * w * w - X, tab)
    f0b, f1b, f2b, _ = table_eval(w * w - X, tab)
    if form >= FORM_FLEXURAL:
        return _combine_flexural(x, w, r, float(form - FORM_FLEXURAL), f0a, f1a, f2a, f0b, f1b, f2b)
    if form == FORM_NU0:
        return _combine_nu0(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)
    return _combine(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)


#: Scale of the solid rod's root-resolution bound (rod_root_noise), in units of the
#: double epsilon. Calibrated against the independent mpmath oracles' roots (Eq. (1) in
#: complex mpmath, the flexural determinant from the potentials): 1462 roots of L(0,n)
#: and F(m,n), m = 1, 2, 5, nu -0.9 to 0.49, at f / f_c - 1 = 1e-8 to 1e-2 above the
#: first four cutoffs and at random frequencies; the actual error was at most 6.6 units
#: (median 1.2, errors above 1e-14), so 20 keeps the bound 3x above every one
#: (tests/pochhammer/test_near_cutoff_resolution.py checks the largest cases).
ROD_VALUE_ULPS = 20.0


@numba.njit(cache=True)
def det_rod_noise(x, w, r, form, tab):
    """:func:`det_rod`'s (D, D_x, D_w), bit for bit, and the root-resolution bound at
    (x, w) from the same Bessel values: ROD_VALUE_ULPS * eps * (N + |D_A| (r w^2 + x^2) +
    |D_B| (w^2 + x^2)) / |x D_x|. N is the sum of the absolute values of D's terms
    (L(0,n)) or the permanent of the absolute values of the F(m,n) matrix: D's change,
    to first order, under one unit of relative rounding of every factor. The other two
    terms are the roundings of A = r w^2 - x^2 and B = w^2 - x^2 (D_A, D_B with A and B
    taken as independent); they dominate near a cutoff, where x^2 is lost in A and B
    and where a shear factor J_m(beta a)-like value is near its zero, so that its own
    relative rounding is no measure of its error. The bound grows as 1 / x^2 towards a
    cutoff (D_x vanishes with x): at w / w_c - 1 = 1e-8 a double root is good to 1e-9
    to 1e-7 only. Infinite where it cannot be formed (outside the table, or D_x = 0).
    The root queries take it from their last evaluation (one table evaluation fewer per
    root than :func:`rod_root_noise`)."""
    X = x * x
    f0a, f1a, f2a, _ = table_eval(r * w * w - X, tab)
    f0b, f1b, f2b, _ = table_eval(w * w - X, tab)
    if form >= FORM_FLEXURAL:
        m = float(form - FORM_FLEXURAL)
        D, Dx_ab, D_A, D_B = combine_flexural_ab(x, w, r, m, f0a, f1a, f2a, f0b, f1b, f2b)
        Dx = Dx_ab - 2.0 * x * (D_A + D_B)
        e11, e12, e13, e21, e22, e23, e31, e32, e33 = flexural_entries(x, w, r, m, f0a, f1a, f0b, f1b, f2b)
        N = (abs(e11) * (abs(e22 * e33) + abs(e23 * e32)) + abs(e12) * (abs(e21 * e33) + abs(e23 * e31))
             + abs(e13) * (abs(e21 * e32) + abs(e22 * e31)))
    else:
        if form == FORM_NU0:
            D, D_X, D_A, D_B = combine_nu0_ab(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)
            N = _term_sum_nu0(x, w, r, f0a, f1a, f0b, f1b)
        else:
            D, D_X, D_A, D_B = combine_ab(x, w, r, f0a, f1a, f2a, f0b, f1b, f2b)
            N = _term_sum(x, w, r, f0a, f1a, f0b, f1b)
        Dx = 2.0 * x * (D_X - D_A - D_B)
    Dw = 2.0 * w * (r * D_A + D_B)
    u = w * w
    N += abs(D_A) * (abs(r * u) + X) + abs(D_B) * (u + X)
    den = abs(x * Dx)
    v = ROD_VALUE_ULPS * 2.220446049250313e-16 * N / den if den > 0.0 else math.inf
    return D, Dx, Dw, v if math.isfinite(v) else math.inf


@numba.njit(cache=True)
def rod_root_noise(x, w, r, form, tab):
    """Relative uncertainty of a solid rod's roots x at fixed w (arrays) that its double
    determinant can resolve (:func:`det_rod_noise`'s bound at each)."""
    out = np.empty(x.shape[0])
    for i in range(x.shape[0]):
        out[i] = det_rod_noise(x[i], w[i], r, form, tab)[3]
    return out


@numba.njit(cache=True)
def _no_noise(D, Dx, Dw):
    """A family's (D, D_x, D_w) with no bound alongside (NaN: the tracer forms it apart)."""
    return D, Dx, Dw, math.nan


@numba.njit(cache=True)
def det_pipe_l(x, w, r, form, tab):
    """A pipe's L(0,n) determinant (FORM_PIPE_L, FORM_PIPE_L_NU0): (D, D_x, D_w)."""
    return pipe_det(x, w, r, tab, form == FORM_PIPE_L_NU0)


@numba.njit(cache=True)
def det_pipe_f(x, w, r, form, tab):
    """A pipe's F(m,n) determinant (FORM_PIPE_F + m; m is in the table): (D, D_x, D_w)."""
    return pipe_f_det(x, w, r, tab)


@numba.njit(cache=True)
def det_pipe_thin(x, w, r, form, tab):
    """A thin pipe's F(m,n) determinant, from the wall's transfer matrix
    (FORM_PIPE_THIN + m): (D, D_x, D_w)."""
    return thin_det(x, w, r, tab)


@numba.njit(cache=True)
def det_pipe_l_noise(x, w, r, form, tab):
    """:func:`det_pipe_l` with its root-resolution bound from the same table values
    (pipe_det_noise), which the root queries take from their last evaluation."""
    return pipe_det_noise(x, w, r, tab, form == FORM_PIPE_L_NU0)


@numba.njit(cache=True)
def det_pipe_f_noise(x, w, r, form, tab):
    return _no_noise(*det_pipe_f(x, w, r, form, tab))


@numba.njit(cache=True)
def det_pipe_thin_noise(x, w, r, form, tab):
    return _no_noise(*det_pipe_thin(x, w, r, form, tab))


def _compile_family(det, detn, name: str) -> types.SimpleNamespace:
    """Copies of the generic continuation functions whose ``det3`` is ``det`` and whose
    ``det3n`` (the same with the root-resolution bound, or NaN) is ``detn``.

    Each copy is the same code object under its own name (``trace_pipe_f``, ...), with
    globals in which det3 and every generic function are this family's: Numba caches a
    function under its qualified name, so the families' machine code never mixes."""
    space = dict(vars(C))
    space["det3"] = det
    space["det3n"] = detn
    kernels = {"det3": det, "det3n": detn}
    for fn_name in C.GENERIC:
        py = getattr(C, fn_name)
        copy = types.FunctionType(py.__code__, space, f"{fn_name}_{name}", py.__defaults__)
        copy.__qualname__ = copy.__name__
        copy.__module__ = C.__name__
        copy.__doc__ = py.__doc__
        kernels[fn_name] = space[fn_name] = numba.njit(cache=True)(copy)
    return types.SimpleNamespace(**kernels)


_ROD = _compile_family(det_rod, det_rod_noise, "rod")
_PIPE_L = _compile_family(det_pipe_l, det_pipe_l_noise, "pipe_l")
_PIPE_F = _compile_family(det_pipe_f, det_pipe_f_noise, "pipe_f")
_PIPE_THIN = _compile_family(det_pipe_thin, det_pipe_thin_noise, "pipe_thin")


def rod_form(form: int) -> bool:
    """Whether ``form`` is a solid rod's (L(0,n) or F(m,n); det_rod)."""
    return form in (FORM_GENERAL, FORM_NU0) or FORM_FLEXURAL <= form < FORM_PIPE_F


def gazis_pipe_f(form: int) -> bool:
    """Whether ``form`` is a pipe's F(m,n) on Gazis's 6x6 (not the thin wall's transfer
    matrix)."""
    return FORM_PIPE_F <= form < FORM_PIPE_THIN


def family(form: int) -> types.SimpleNamespace:
    """The kernels for ``form``: ``det3``, ``newton_w``, ``trace``, ``branch_nodes``,
    ``solve_queries``, ``values_at_x`` (and the helpers they call), each with the
    signature of :mod:`pochhammer._continuation`'s function of that name."""
    if gazis_pipe_f(form):
        return _PIPE_F
    if form >= FORM_PIPE_THIN:
        return _PIPE_THIN
    if form in (FORM_PIPE_L, FORM_PIPE_L_NU0):
        return _PIPE_L
    return _ROD


__all__ = ["family", "rod_form", "gazis_pipe_f", "det_rod", "rod_root_noise", "det_pipe_l", "det_pipe_f",
           "det_pipe_thin", "_hermite",
           "_backward_error", "order_by_query"]
