"""Public functions of the tracer, in SI units."""

from __future__ import annotations

import math

import numpy as np
from scipy import special

from ._results import Branch, DispersionCurves, ModeSet, ZGVPoints, spell_label
from ._rod import Rod
from ._flexural import cutoffs_flexural
from ._torsional import torsional_zeros
from ._tracer import MAX_ITER, RTOL, Roots, TracerError, cutoffs_dimensionless, solve_roots
from .checks import as_float_array, require_finite, require_integer, require_positive

__all__ = ["FAMILIES", "modes_at", "dispersion", "phase_velocity", "group_velocity",
           "cutoff_frequencies", "mode_label", "frequencies_at", "zgv_points"]

#: The mode families: L(0,n), T(0,n) (order 0) and F(m,n) (order m >= 1).
FAMILIES = ("longitudinal", "torsional", "flexural")


def _check_rod(rod, family: str = "longitudinal"):
    """A Rod or a Pipe (every family is traced for both)."""
    from ._pipe import Pipe

    if isinstance(rod, Pipe):
        return rod
    if not isinstance(rod, Rod):
        raise TypeError(f"rod={rod!r} must be a pochhammer.Rod or pochhammer.Pipe")
    return rod


def _eta(rod) -> float:
    return getattr(rod, "radius_ratio", 0.0)


def _check_family(family, order) -> int:
    """The circumferential order m, checked against the family."""
    if family not in FAMILIES:
        raise ValueError(f"family={family!r} must be one of {', '.join(map(repr, FAMILIES))}")
    order = require_integer("order", order, minimum=0)
    if family == "flexural" and order < 1:
        raise ValueError(f"order={order!r}: the flexural modes F(m,n) have order m >= 1 (m = 0 is "
                         "the longitudinal and torsional families)")
    if family != "flexural" and order != 0:
        raise ValueError(f"order={order!r}: {family} modes have order 0; modes of order m >= 1 are "
                         "family='flexural'")
    return order


def mode_label(family: str, order: int, n: int) -> str:
    """``"L(0,n)"``, ``"T(0,n)"`` or ``"F(m,n)"``.

    >>> mode_label("flexural", 2, 1)
    'F(2,1)'
    """
    return spell_label(family, _check_family(family, order), n)


def _dimensionless(rod, name: str, f):
    """omega a / c_s of the frequencies ``f`` (Hz, array or scalar), refusing an overflow."""
    with np.errstate(over="ignore"):
        w = 2.0 * math.pi * np.asarray(f, dtype=float) * rod.radius / rod.c_s
    if not np.all(np.isfinite(w)):
        bad = float(np.asarray(f, dtype=float)[~np.isfinite(w)].flat[0]) if w.ndim else float(f)
        what = f"{name} contains {bad!r} Hz" if w.ndim else f"{name}={bad!r} Hz"
        raise ValueError(f"{what}: with radius {rod.radius!r} m and c_s = {rod.c_s!r} m/s its "
                         "omega a/c_s overflows a double")
    return w


def _branches(rod, roots: Roots, f_of_root, family: str, order: int) -> tuple:
    """The roots grouped into Branch objects, each ordered by wavenumber (then frequency),
    with its cutoff (Hz) from ``roots.cutoffs``."""
    k, vp, vg = _si(rod, roots, family)
    hz = rod.c_s / (2 * math.pi * rod.radius)
    out = []
    for n in np.unique(roots.mode):
        sel = np.flatnonzero(roots.mode == n)
        sel = sel[np.lexsort((f_of_root[sel], k[sel]))]
        cut = roots.cutoffs[n - 1] * hz if n - 1 < roots.cutoffs.size else math.nan
        out.append(Branch(int(n), float(cut), f_of_root[sel], k[sel], vp[sel], vg[sel],
                          roots.converged[sel], roots.residual[sel], tuple(roots.reason[sel]),
                          family, order))
    return tuple(out)


def _roots(rod: Rod, frequencies, rtol, precision, dps, strict, progress=False,
           maxiter=MAX_ITER, family="longitudinal", order=0) -> tuple[np.ndarray, Roots]:
    f = as_float_array("frequencies", frequencies, minimum=0.0)
    w = _dimensionless(rod, "frequencies", f)
    return f, solve_roots(rod.speed_ratio_squared, w, rtol=rtol, precision=precision, dps=dps,
                          strict=strict, progress=progress, maxiter=maxiter, order=order,
                          torsional=family == "torsional", eta=_eta(rod))


#: Phase speed (m/s) of the lowest mode at omega = 0, its long-wave limit: L(0,1) at c_0,
#: T(0,1) at c_s, F(1,1) (Euler-Bernoulli, c_ph ~ sqrt(omega)) at 0.
_V_PHASE_AT_ZERO = {"longitudinal": lambda rod: rod.c_bar, "torsional": lambda rod: rod.c_s,
                    "flexural": lambda rod: 0.0}


def _si(rod: Rod, roots: Roots, family: str = "longitudinal"):
    """wavenumber (rad/m), phase and group velocity (m/s) of every root."""
    k = roots.x / rod.radius
    with np.errstate(divide="ignore", invalid="ignore"):
        vp = np.where(roots.x > 0, rod.c_s * roots.w / np.where(roots.x > 0, roots.x, 1.0), np.inf)
    vp = np.where((roots.x == 0) & (roots.w == 0), _V_PHASE_AT_ZERO[family](rod), vp)
    vg = rod.c_s * roots.slope
    return k, vp, vg


def modes_at(rod: Rod, frequency: float, *, family: str = "longitudinal", order: int = 0,
             rtol: float = RTOL, precision: str = "double", dps: int = 30, strict: bool = True,
             maxiter: int = MAX_ITER) -> ModeSet:
    """Every propagating mode of one family of ``rod`` at one frequency.

    Parameters
    ----------
    rod : Rod
    frequency : float
        Frequency f, Hz (>= 0).
    family : {"longitudinal", "torsional", "flexural"}
        L(0,n) (default), T(0,n) or F(m,n).
    order : int
        Circumferential order m: 0 for the longitudinal and torsional families (default),
        m >= 1 for the flexural family.
    rtol : float, optional
        Relative tolerance on each wavenumber (default :data:`pochhammer.RTOL`).
    precision : {"double", "mpmath"}
        With "mpmath", every root is polished by Newton's method at ``dps`` digits.
    dps : int
        Decimal digits for the mpmath polish.
    strict : bool
        Raise :class:`TracerError` if a root does not converge (default); with False it
        is returned with ``converged`` False.
    maxiter : int
        Iteration cap of each root's Newton iteration (default 60); a root that does not
        meet ``rtol`` within it has not converged.

    Returns
    -------
    ModeSet
        Roots ordered by wavenumber. Between the zero-group-velocity point of a
        backward-wave branch and its cutoff, both roots of that branch are included.

    References
    ----------
    L. Pochhammer, J. reine angew. Math. 81 (1876) 324-336; C. Chree, Trans. Camb. Phil.
    Soc. 14 (1889) 250-369 (the frequency equation); Y.-H. Pao and R. D. Mindlin, J. Appl.
    Mech. 27 (1960) 513-520 (flexural modes). The tracer is checked against the table of
    D. Bancroft, Phys. Rev. 59 (1941) 588-593.

    Examples
    --------
    >>> from pochhammer import PAPER_ROD, modes_at
    >>> m = modes_at(PAPER_ROD, 300e3)
    >>> m.label
    ('L(0,1)',)
    >>> modes_at(PAPER_ROD, 300e3, family="flexural", order=1).label
    ('F(1,3)', 'F(1,2)', 'F(1,1)')
    """
    f = require_finite("frequency", frequency)
    order = _check_family(family, order)
    _, roots = _roots(_check_rod(rod, family), [f], rtol, precision, dps, strict, maxiter=maxiter,
                      family=family, order=order)
    k, vp, vg = _si(rod, roots, family)
    return ModeSet(f, k, vp, vg, roots.mode, tuple(mode_label(family, order, n) for n in roots.mode),
                   roots.converged, roots.residual, tuple(roots.reason), family, order, rod)


def dispersion(rod: Rod, frequencies, *, family: str = "longitudinal", order: int = 0,
               rtol: float = RTOL, precision: str = "double", dps: int = 30, strict: bool = True,
               progress: bool | None = False, maxiter: int = MAX_ITER) -> DispersionCurves:
    """Trace every branch of one family of ``rod`` at the given frequencies (Hz, >= 0).

    Options as in :func:`modes_at` (``family`` and ``order`` choose L(0,n), T(0,n) or
    F(m,n)); ``progress`` draws a bar during the mpmath polish
    (True, or None for "when stderr is a terminal"; default off). Returns a
    :class:`DispersionCurves`.

    Notes
    -----
    Branches are traced by continuation in k from their exact cutoffs; the roots at the
    frequencies asked for are then found on each branch. See ``docs/method.md``.

    Examples
    --------
    >>> import numpy as np
    >>> from pochhammer import PAPER_ROD, dispersion
    >>> curves = dispersion(PAPER_ROD, np.linspace(0, 300e3, 31))
    >>> [b.label for b in curves.branches]
    ['L(0,1)']
    """
    order = _check_family(family, order)
    rod = _check_rod(rod, family)
    f, roots = _roots(rod, frequencies, rtol, precision, dps, strict, progress, maxiter,
                      family, order)
    return DispersionCurves(rod, f, _branches(rod, roots, f[roots.query], family, order),
                            family, order)


def _forward(rod, frequencies, mode, rtol, which, family, order):
    require_integer("mode", mode, minimum=1)  # n of L(0,n), T(0,n), F(m,n)
    order = _check_family(family, order)
    f, roots = _roots(_check_rod(rod, family), frequencies, rtol, "double", 30, True, family=family,
                      order=order)
    k, vp, vg = _si(rod, roots, family)
    out = np.full(f.size, np.nan)
    # the forward root of the branch: positive group velocity, largest k if several
    for i in np.flatnonzero((roots.mode == mode) & (vg > 0)):
        q = roots.query[i]
        out[q] = vp[i] if which == "phase" else vg[i]
    return out


def phase_velocity(rod: Rod, frequencies, mode: int = 1, *, family: str = "longitudinal",
                   order: int = 0, rtol: float = RTOL) -> np.ndarray:
    """Phase velocity (m/s) of the forward branch of L(0,mode) (or of T(0,mode), F(order,mode)
    with ``family``); NaN where it does not propagate (below its cutoff or
    zero-group-velocity point).

    Examples
    --------
    >>> from pochhammer import PAPER_ROD, phase_velocity
    >>> float(phase_velocity(PAPER_ROD, [1e3])[0]) / PAPER_ROD.c_bar  # doctest: +ELLIPSIS
    0.99999...
    """
    return _forward(rod, frequencies, mode, rtol, "phase", family, order)


def group_velocity(rod: Rod, frequencies, mode: int = 1, *, family: str = "longitudinal",
                   order: int = 0, rtol: float = RTOL) -> np.ndarray:
    """Group velocity dω/dk (m/s) of the forward branch of L(0,mode) (or T(0,mode),
    F(order,mode) with ``family``); NaN where it does not propagate."""
    return _forward(rod, frequencies, mode, rtol, "group", family, order)


def cutoff_frequencies(rod: Rod, count: int, *, family: str = "longitudinal", order: int = 0,
                       with_factors: bool = False):
    """The first ``count`` cutoff frequencies (Hz) of a family, exact, ascending.

    They are the roots of the k = 0 factors of the frequency equation:

    * L(0,n), n >= 2: ``J1(beta a) = 0`` ("shear") or
      ``2 J1(alpha a) - (c_p/c_s)^2 (alpha a) J0(alpha a) = 0`` ("dilatational");
      of a pipe (inner radius a, outer b), ``J1(beta a) Y1(beta b) - J1(beta b) Y1(beta a)
      = 0`` ("shear") or the 2x2 of the dilatational field's sigma_rr at both surfaces
      ("dilatational", Gazis 1959);
    * T(0,n), n >= 2: ``J2(beta a) = 0`` ("shear");
    * F(m,n): ``J_m'(beta a) = 0`` ("axial shear") or the in-plane (plane-strain)
      vibrations of the disc ("plane strain"); of a pipe, ``J_m'(beta a) Y_m'(beta b) -
      J_m'(beta b) Y_m'(beta a) = 0`` ("axial shear") or the in-plane vibrations of the
      ring ("plane strain", a 4x4 of both fields' sigma_rr and sigma_rtheta at both
      surfaces; Gazis 1959).

    L(0,1), T(0,1) and F(1,1) start at f = 0 and are not listed (F(m,1), m >= 2, has a
    cutoff and is). With ``with_factors`` returns ``(frequencies, factors)``, the second a
    tuple naming each cutoff's factor.

    >>> from pochhammer import PAPER_ROD
    >>> f, why = cutoff_frequencies(PAPER_ROD, 2, family="flexural", order=1, with_factors=True)
    >>> why
    ('axial shear', 'plane strain')
    """
    order = _check_family(family, order)
    rod = _check_rod(rod, family)
    count = require_integer("count", count, minimum=1)
    r = rod.speed_ratio_squared
    w_lim = 4.0 * count + 8.0
    while True:
        if family == "longitudinal" and _eta(rod) > 0.0:
            from ._pipe_longitudinal import pipe_cutoffs

            w, why = pipe_cutoffs(r, _eta(rod), w_lim)
            why = np.asarray(why, dtype=object)
        elif family == "longitudinal":
            shear = special.jn_zeros(1, int(w_lim / math.pi) + 3)
            shear = shear[shear <= w_lim]
            w = cutoffs_dimensionless(r, w_lim)
            why = np.where(np.isin(w, shear), "shear", "dilatational")
        elif family == "torsional":
            w = torsional_zeros(_eta(rod), w_lim)
            why = np.full(w.size, "shear")
        elif _eta(rod) > 0.0:
            from ._pipe_flexural import pipe_f_cutoffs

            w, why = pipe_f_cutoffs(r, _eta(rod), order, w_lim)
        else:
            w, why = cutoffs_flexural(r, order, w_lim)
        if w.size >= count:
            break
        w_lim *= 2
    f = w[:count] * rod.c_s / (2 * math.pi * rod.radius)
    return (f, tuple(str(v) for v in why[:count])) if with_factors else f


def frequencies_at(rod: Rod, wavenumbers, *, fmax: float, family: str = "longitudinal",
                   order: int = 0, rtol: float = RTOL) -> DispersionCurves:
    """Every branch's frequency at the given real wavenumbers (rad/m, >= 0), up to ``fmax``.

    The view an eigen solver gives: at each k, the frequencies f_1(k) < f_2(k) < ... of
    the family that are at most ``fmax`` (Hz), the n-th labelled n (its rank at that k),
    with phase and group velocity. Found on the branches the tracer follows in k, each
    frequency by Newton's method in omega at that k.

    Returns
    -------
    DispersionCurves
        With ``wavenumbers`` the k asked for and ``frequencies`` the frequencies found.

    Examples
    --------
    >>> from pochhammer import PAPER_ROD, frequencies_at
    >>> c = frequencies_at(PAPER_ROD, [0.0, 500.0], fmax=400e3)
    >>> [b.label for b in c.branches]
    ['L(0,1)', 'L(0,2)', 'L(0,3)']
    """
    from ._kview import frequencies_dimensionless

    order = _check_family(family, order)
    rod = _check_rod(rod, family)
    kq = as_float_array("wavenumbers", wavenumbers, minimum=0.0)
    fmax = require_positive("fmax", fmax)
    with np.errstate(over="ignore"):
        x = kq * rod.radius
    if not np.all(np.isfinite(x)):
        raise ValueError(f"wavenumbers holds {float(kq[~np.isfinite(x)][0])!r} rad/m: k a overflows")
    rtol = require_positive("rtol", rtol)
    q, mode, w, slope, conv, res, cutoffs = frequencies_dimensionless(
        rod.speed_ratio_squared, x, float(_dimensionless(rod, "fmax", fmax)), order=order,
        torsional=family == "torsional", rtol=rtol, eta=_eta(rod))
    if not conv.all():
        i = int(np.flatnonzero(~conv)[0])
        why = f"backward error {res[i]:.3g}"
        if _eta(rod) > 0.0 and res[i] <= rtol:  # flagged by _kview: the wall's cancellation
            why = (f"the double-precision determinant of this pipe cannot resolve it to rtol={rtol:g} "
                   "and its mpmath polish did not converge; its thin wall costs digits "
                   "(docs/families.md): pass a larger rtol")
        raise TracerError(f"{mode_label(family, order, int(mode[i]))} at k = {kq[q[i]]!r} rad/m did "
                          f"not converge ({why})")
    roots = Roots(q, mode, x[q], w, slope, conv, res, cutoffs, np.full(q.size, "", dtype=object))
    f = w * rod.c_s / (2 * math.pi * rod.radius)
    return DispersionCurves(rod, np.unique(f), _branches(rod, roots, f, family, order), family,
                            order, kq)


def zgv_points(rod: Rod, *, fmax: float, family: str = "longitudinal", order: int = 0) -> ZGVPoints:
    """Every zero-group-velocity point of a family with frequency up to ``fmax`` (Hz).

    Each is the root of D = dD/dk = 0 (a 2-D solve), polished in mpmath at
    :data:`pochhammer._kview.ZGV_DPS` digits from where the tracer finds the slope of a
    branch change sign; between a point and its branch's cutoff the branch carries a
    backward wave. T(0,n) has none.

    Examples
    --------
    >>> from pochhammer import PAPER_ROD, zgv_points
    >>> z = zgv_points(PAPER_ROD, fmax=400e3, family="flexural", order=2)
    >>> z.label, round(float(z.frequency[0]) / 1e3, 1)
    (('F(2,1)',), 230.9)
    """
    from ._kview import zgv_dimensionless

    order = _check_family(family, order)
    rod = _check_rod(rod, family)
    fmax = require_positive("fmax", fmax)
    pts = [] if family == "torsional" else zgv_dimensionless(
        rod.speed_ratio_squared, float(_dimensionless(rod, "fmax", fmax)), order=order,
        eta=_eta(rod))
    mode = np.array([p[0] for p in pts], dtype=np.int64)
    k = np.array([p[1] for p in pts]) / rod.radius
    f = np.array([p[2] for p in pts]) * rod.c_s / (2 * math.pi * rod.radius)
    return ZGVPoints(f, k, mode, tuple(mode_label(family, order, int(n)) for n in mode), family, order)
