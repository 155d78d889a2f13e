"""Public functions of the tracer, in SI units."""

from __future__ import annotations

import math

import numpy as np

from ._results import Branch, DispersionCurves, ModeSet
from ._rod import Rod
from ._tracer import MAX_ITER, RTOL, Roots, cutoffs_dimensionless, solve_roots
from .checks import as_float_array, require_finite, require_integer

__all__ = ["modes_at", "dispersion", "phase_velocity", "group_velocity", "cutoff_frequencies"]


def _check_rod(rod) -> Rod:
    if not isinstance(rod, Rod):
        raise TypeError(f"rod={rod!r} must be a pochhammer.Rod")
    return rod


def _roots(rod: Rod, frequencies, rtol, precision, dps, strict, progress=False,
           maxiter=MAX_ITER) -> tuple[np.ndarray, Roots]:
    f = as_float_array("frequencies", frequencies, minimum=0.0)
    with np.errstate(over="ignore"):
        w = 2.0 * math.pi * f * rod.radius / rod.c_s
    if not np.all(np.isfinite(w)):
        bad = f[~np.isfinite(w)][0]
        raise ValueError(f"frequencies contains {float(bad)!r} Hz: with radius {rod.radius!r} m and c_s = "
                         f"{rod.c_s!r} m/s its omega a/c_s overflows a double")
    return f, solve_roots(rod.speed_ratio_squared, w, rtol=rtol, precision=precision, dps=dps,
                          strict=strict, progress=progress, maxiter=maxiter)


def _si(rod: Rod, roots: Roots):
    """wavenumber (rad/m), phase and group velocity (m/s) of every root."""
    k = roots.x / rod.radius
    with np.errstate(divide="ignore", invalid="ignore"):
        vp = np.where(roots.x > 0, rod.c_s * roots.w / np.where(roots.x > 0, roots.x, 1.0), np.inf)
    vp = np.where((roots.x == 0) & (roots.w == 0), rod.c_bar, vp)  # L(0,1) at omega = 0
    vg = rod.c_s * roots.slope
    return k, vp, vg


def modes_at(rod: Rod, frequency: float, *, rtol: float = RTOL, precision: str = "double",
             dps: int = 30, strict: bool = True, maxiter: int = MAX_ITER) -> ModeSet:
    """Every propagating longitudinal mode of ``rod`` at one frequency.

    Parameters
    ----------
    rod : Rod
    frequency : float
        Frequency f, Hz (>= 0).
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
    Soc. 14 (1889) 250-369 (the frequency equation). The tracer is checked against the
    table of D. Bancroft, Phys. Rev. 59 (1941) 588-593.

    Examples
    --------
    >>> from pochhammer import PAPER_ROD, modes_at
    >>> m = modes_at(PAPER_ROD, 300e3)
    >>> m.label
    ('L(0,1)',)
    """
    f = require_finite("frequency", frequency)
    _, roots = _roots(_check_rod(rod), [f], rtol, precision, dps, strict, maxiter=maxiter)
    k, vp, vg = _si(rod, roots)
    return ModeSet(f, k, vp, vg, roots.mode, tuple(f"L(0,{n})" for n in roots.mode),
                   roots.converged, roots.residual, tuple(roots.reason))


def dispersion(rod: Rod, frequencies, *, rtol: float = RTOL, precision: str = "double",
               dps: int = 30, strict: bool = True, progress: bool | None = False,
               maxiter: int = MAX_ITER) -> DispersionCurves:
    """Trace every L(0,n) branch of ``rod`` at the given frequencies (Hz, >= 0).

    Options as in :func:`modes_at`; ``progress`` draws a bar during the mpmath polish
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
    rod = _check_rod(rod)
    f, roots = _roots(rod, frequencies, rtol, precision, dps, strict, progress, maxiter)
    k, vp, vg = _si(rod, roots)
    fq = f[roots.query]
    branches = []
    for n in np.unique(roots.mode):
        sel = np.flatnonzero(roots.mode == n)
        sel = sel[np.lexsort((fq[sel], k[sel]))]
        cut = roots.cutoffs[n - 1] * rod.c_s / (2 * math.pi * rod.radius) if n - 1 < roots.cutoffs.size else math.nan
        branches.append(Branch(int(n), float(cut), fq[sel], k[sel], vp[sel], vg[sel],
                               roots.converged[sel], roots.residual[sel],
                               tuple(roots.reason[sel])))
    return DispersionCurves(rod, f, tuple(branches))


def _forward(rod, frequencies, mode, rtol, which):
    require_integer("mode", mode, minimum=1)  # n of L(0,n)
    f, roots = _roots(_check_rod(rod), frequencies, rtol, "double", 30, True)
    k, vp, vg = _si(rod, roots)
    out = np.full(f.size, np.nan)
    # the forward root of the branch: positive group velocity, largest k if several
    for i in np.flatnonzero((roots.mode == mode) & (vg > 0)):
        q = roots.query[i]
        out[q] = vp[i] if which == "phase" else vg[i]
    return out


def phase_velocity(rod: Rod, frequencies, mode: int = 1, *, rtol: float = RTOL) -> np.ndarray:
    """Phase velocity (m/s) of the forward branch of L(0,mode); NaN where it does not
    propagate (below its cutoff or zero-group-velocity point).

    Examples
    --------
    >>> from pochhammer import PAPER_ROD, phase_velocity
    >>> float(phase_velocity(PAPER_ROD, [1e3])[0]) / PAPER_ROD.c_bar  # doctest: +ELLIPSIS
    0.99999...
    """
    return _forward(rod, frequencies, mode, rtol, "phase")


def group_velocity(rod: Rod, frequencies, mode: int = 1, *, rtol: float = RTOL) -> np.ndarray:
    """Group velocity dω/dk (m/s) of the forward branch of L(0,mode); NaN where it does
    not propagate."""
    return _forward(rod, frequencies, mode, rtol, "group")


def cutoff_frequencies(rod: Rod, count: int) -> np.ndarray:
    """The first ``count`` cutoff frequencies (Hz): those of L(0,2), ..., L(0,count+1).

    They are the exact roots of the k = 0 factorisation ``J1(beta a) = 0`` or
    ``2 J1(alpha a) - (c_p/c_s)^2 (alpha a) J0(alpha a) = 0`` (L(0,1) has none).
    """
    rod = _check_rod(rod)
    count = require_integer("count", count, minimum=1)
    w_lim = 4.0 * count + 8.0
    while True:
        w = cutoffs_dimensionless(rod.speed_ratio_squared, w_lim)
        if w.size >= count:
            break
        w_lim *= 2
    return w[:count] * rod.c_s / (2 * math.pi * rod.radius)
