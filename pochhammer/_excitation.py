"""How strongly a load on a cross-section excites each guided mode of a rod or pipe.

Normal-mode theory of a lossless waveguide (B. A. Auld, Acoustic Fields and Waves in
Solids, vol. II, ch. 10; for rods, W. B. Fraser, J. Sound Vib. 43, 1975): a load f(r,
theta) per unit area applied on the section z = 0 of an infinite rod, harmonic as
exp(-i omega t), launches each propagating mode n into z > 0 with amplitude

    alpha_n = (integral over the section of conj(v_n) . f dS) / (4 |P_n|)

where v_n = -i omega u_n is the mode's velocity field at unit amplitude and P_n its
time-averaged axial power. A mode whose power runs towards -z at k > 0 (a backward
wave, c_g < 0) is launched as its mirror image, k -> -k. Evanescent modes carry no
power and die out away from the load.

Units as in :mod:`pochhammer._shapes` (r in rod radii, x = k a, w = omega a / c_s, shear
modulus 1); the fields of a root are its null vector, whose arbitrary scale cancels in
alpha_n u_n. For each load kind the integral over theta is done analytically:

    longitudinal, axial load q(r) / (pi a^2) per unit force (2 int q r dr = 1):
        conj(v) . f integrated = 2 omega sigma int W q r dr
    flexural (m = 1), lateral load g(r) cos/sin theta / (pi a^2) per unit force along
        theta = 0 (2 int g r dr = 1):  i omega int (U - V) g r dr
    torsional, shear load h(r) / a^3 per unit torque (2 pi int h r^2 dr = 1):
        i omega (2 pi / a) int V h r dr

(sigma = -1 for the mirror image, whose u_z changes sign). The power is
P = (omega mu a Theta / 2) int (U s_rz + V s_thetaz - W s_zz) r dr, Theta = 2 pi for
m = 0 and pi for m >= 1 (the mean of cos^2 and sin^2 over a turn).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._results import check_pipe_profile
from ._shapes import _at_root, _combine, _stresses, gauss01, section_quadrature, to_floats

__all__ = ["LOADS", "load_rule", "excitation_dimensionless", "excitation", "Excitation"]

#: The named load distributions over the section, per family.
LOADS = {"longitudinal": ("uniform", "axis", "rim"), "torsional": ("uniform", "rim"),
         "flexural": ("uniform",)}


def load_rule(family: str, load, points: int, eta: float = 0.0):
    """(nodes, weights): int_eta^1 g(r) q(r) r dr ~ sum weights g(nodes) for the load's
    weight q normalised per unit force (or torque), on ``points`` Gauss-Legendre nodes
    across the section (r in outer radii; eta = inner / outer radius, 0 for a rod) for a
    distributed load; a point rule for "axis" and "rim" (the outer surface).

    ``load`` is a name from :data:`LOADS` or a callable q(r) (r in outer radii, an
    array), normalised here. For the torsional family the weight returned already
    includes the 2 pi of the torque's normalisation, so that the load integral is
    sum weights V.
    """
    r01, wt01 = gauss01(points)
    r = eta + (1.0 - eta) * r01
    wt = (1.0 - eta) * wt01
    names = tuple(n for n in LOADS[family] if not (eta > 0 and n == "axis"))
    if not callable(load) and load not in names:
        raise ValueError(f"load={load!r} must be one of {', '.join(map(repr, names))} for the "
                         f"{family} family{' of a pipe' if eta > 0 else ''}, or a callable q(r) "
                         "(r in outer radii)")
    if callable(load):
        q = np.asarray(load(r), dtype=float)
        if q.shape != r.shape or not np.all(np.isfinite(q)):
            raise ValueError(f"load returned shape {q.shape} or non-finite values for {r.size} radii")
        if family == "torsional":
            norm = 2 * math.pi * np.sum(wt * q * r * r)
            scale = 2 * math.pi
        else:
            norm = 2 * np.sum(wt * q * r)
            scale = 1.0
        if norm == 0 or not math.isfinite(norm):
            raise ValueError("load integrates to zero over the section: no net force (or torque) "
                             "to normalise by")
        return r, scale * wt * q * r / norm
    if load == "axis":
        return np.array([0.0]), np.array([0.5])
    if load == "rim":
        return np.array([1.0]), np.array([1.0 if family == "torsional" else 0.5])
    # "uniform": q = const for a force; for a torque the linear (Saint-Venant) shear
    # h = c r with 2 pi int h r^2 dr = 1 over the section: c = 2 / (pi (1 - eta^4))
    if family == "torsional":
        return r, 2 * math.pi * wt * (2 / (math.pi * (1 - eta ** 4))) * r * r
    return r, wt * r / (1 - eta * eta)


def excitation_dimensionless(family, m, x, w, ratio, nodes, weights, probe):
    """For one propagating root: (load integral L, power integral I_P, U, V, W at probe).

    L is int (load's component of the field) q r dr by the rule (nodes, weights): W for
    the longitudinal family, U - V for the flexural, V for the torsional. I_P =
    int (U s_rz + V s_thetaz - W s_zz) r dr by Gauss-Legendre quadrature, exact to
    rounding with 40 + 2 (x + w) nodes (the fields are entire in r). Both on the same
    (arbitrary) scale of the null vector.
    """
    rq, wq = section_quadrature(x, w)
    n = rq.size
    r = np.concatenate([rq, np.asarray(nodes, dtype=float), np.asarray(probe, dtype=float).ravel()])
    out = _at_root(_integrals, family, m, x, w, ratio, r, wq, np.asarray(weights, dtype=float), n,
                   len(nodes))
    L, ip, U, V, W = out
    return float(L), float(ip), to_floats(U), to_floats(V), to_floats(W)


def _integrals(family, m, x, w, ratio, lam, r, wq, weights, n, n_nodes):
    return integrals_of(_combine(family, m, x, w, lam, r, ratio), family, m, x, lam, wq, weights,
                        n, n_nodes)


def integrals_of(f, family, m, x, lam, wq, weights, n, n_nodes, n_probe=None):
    """(load integral, power integral, U, V, W at the probe) from a mode's fields f at
    radii [quadrature nodes (n), load nodes (n_nodes), probe points (n_probe, default
    the rest)]."""
    s = _stresses(f, m, x, lam)
    U, V, W = f[0], f[1], f[2]
    q = slice(0, n)
    power = np.sum(wq * (U[q] * s["rz"][q] + V[q] * s["tz"][q] - W[q] * s["zz"][q]))
    ld = slice(n, n + n_nodes)
    comp = {"longitudinal": W[ld], "torsional": V[ld], "flexural": U[ld] - V[ld]}[family]
    load = np.sum(weights * comp)
    p = slice(n + n_nodes, None if n_probe is None else n + n_nodes + n_probe)
    return load, power, U[p], V[p], W[p]


@dataclass(frozen=True, eq=False)
class Excitation:
    """What a load on a section launches into z > 0 at each traced root (SI units).

    One entry per propagating root of the family at the frequencies asked for. With the
    time factor exp(-i omega t), the launched wave's displacement at the sensor point
    (radius, angle) is ``displacement * exp(i wavenumber z)`` per unit load (N, or N m
    for a torque), for z beyond the evanescent near field.

    Attributes
    ----------
    frequency : ndarray
        Hz.
    mode : ndarray of int
        n of the branch (L(0,n), T(0,n), F(m,n)).
    label : tuple of str
    wavenumber : ndarray
        rad/m of the launched wave: the root's k, or -k for a backward-wave root (its
        power runs to -z at +k, so the load launches its mirror image).
    group_velocity : ndarray
        m/s of the launched wave (> 0, away from the load; 0 at a cutoff).
    displacement : ndarray (n_roots, 3), complex
        (u_r, u_theta, u_z) at the sensor point per unit load, m/N (m/(N m) for a torque).
    family : str
    order : int
    end : bool
        True: twice the section response (the load on the end of a semi-infinite rod).
    """

    frequency: np.ndarray
    mode: np.ndarray
    label: tuple
    wavenumber: np.ndarray
    group_velocity: np.ndarray
    displacement: np.ndarray
    family: str
    order: int
    end: bool

    def __len__(self) -> int:
        return int(self.frequency.size)

    def to_dict(self) -> dict:
        """Plain-Python form (JSON-ready): one entry per root, the complex displacement
        as real and imaginary parts."""
        d = self.displacement
        return dict(family=self.family, order=self.order, end=self.end,
                    frequency_hz=self.frequency.tolist(), mode=self.mode.tolist(),
                    label=list(self.label), wavenumber_rad_m=self.wavenumber.tolist(),
                    group_velocity_m_s=self.group_velocity.tolist(),
                    displacement_real_m_per_n=d.real.tolist(),
                    displacement_imag_m_per_n=d.imag.tolist())


def excitation(rod, frequencies, *, family: str = "longitudinal", order: int = 0, load="uniform",
               radius: float | None = None, angle: float = 0.0, end: bool = True,
               progress: bool | None = False) -> Excitation:
    """The amplitude with which a load on a rod's section launches each propagating mode.

    Normal-mode theory of the lossless waveguide (B. A. Auld, Acoustic Fields and Waves
    in Solids, 1990, ch. 10): alpha_n = (integral of conj(v_n) . f dS) / (4 |P_n|), the
    load's work on the mode over four times its time-averaged power, both by quadrature
    of the mode shape at the traced root (:mod:`pochhammer._excitation`).

    Parameters
    ----------
    rod : Rod or Pipe
        A solid rod or a pipe (for a pipe the distributed loads act across the wall; "rim"
        is its outer surface, and "axis" does not exist).
    frequencies : array_like
        Hz, > 0, increasing (as for :func:`pochhammer.dispersion`); empty: only the
        parameters are checked.
    family, order : str, int
        "longitudinal" (0), "torsional" (0) or "flexural" (1: a net lateral force
        excites only m = 1).
    load : str or callable
        The load's spread over the section: a name of :data:`LOADS` for the family, or
        a callable q(r) (r in rod radii) normalised here to unit force (torque).
        Longitudinal: axial force, "uniform", "axis" (on the axis) or "rim" (a ring at
        the surface); torsional: torque, "uniform" (the linear Saint-Venant shear) or
        "rim"; flexural: a lateral force along theta = 0, "uniform".
    radius : float, optional
        The sensor point's distance from the axis, m (default: the surface).
    angle : float
        The sensor point's angle from the lateral load's direction, rad (flexural).
    end : bool
        True (default): twice the response to a section load of an infinite rod, which
        is the end load of a semi-infinite rod exactly for a torque and in the bar
        limit; False: the section load itself (half the energy each way).
    progress : bool or None
        A bar on stderr while the roots' mode shapes are integrated (True; None: when
        stderr is a terminal).

    Raises
    ------
    ValueError
        Bad parameters.
    TracerError
        A root that did not converge, or whose power and group velocity disagree in sign.
    """
    from ._api import dispersion
    from ._rod import Rod
    from .progress import Progress
    from ._tracer import TracerError
    from .checks import require_finite

    from ._pipe import Pipe

    pipe = isinstance(rod, Pipe)
    if not (isinstance(rod, Rod) or pipe):
        raise ValueError(f"rod={rod!r} must be a pochhammer.Rod or a pochhammer.Pipe")
    family, order = _check_load_family(family, order)
    a, cs, mu = rod.radius, rod.c_s, rod.shear_modulus
    eta = rod.radius_ratio if pipe else 0.0
    r0 = a if radius is None else require_finite("radius", radius)
    if not eta * a * (1 - 1e-12) <= r0 <= a * (1 + 1e-12):
        raise ValueError(f"radius={radius!r} m must lie in [{eta * a!r}, {a!r}] (across the "
                         f"{'wall' if pipe else 'rod'})")
    angle = require_finite("angle", angle)
    if not isinstance(end, (bool, np.bool_)):
        raise ValueError(f"end={end!r} must be True or False")
    nodes, weights = load_rule(family, load, 64, eta)
    if np.size(frequencies) == 0:  # nothing to trace: the parameters are checked, that is all
        return Excitation(np.zeros(0), np.zeros(0, dtype=int), (), np.zeros(0), np.zeros(0),
                          np.zeros((0, 3), dtype=complex), family, order, bool(end))
    curves = dispersion(rod, frequencies, family=family, order=order)
    theta = 2 * math.pi if order == 0 else math.pi
    cm, sm = math.cos(order * angle), math.sin(order * angle)
    factor = 2.0 if end else 1.0
    for b in curves.branches:  # every root trusted before any is used
        bad = ~np.asarray(b.converged, dtype=bool)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise TracerError(f"{b.label} at {b.frequency[i]!r} Hz did not converge: its excitation "
                              "cannot be trusted")
    rows = []
    with Progress(sum(b.frequency.size for b in curves.branches), "excitation", enabled=progress) as bar:
        for b in curves.branches:
            for i in range(b.frequency.size):
                k, cg, f = float(b.wavenumber[i]), float(b.group_velocity[i]), float(b.frequency[i])
                om = 2 * math.pi * f
                if pipe and family == "torsional":
                    L, ip, U, V, W = _pipe_torsional(k * a, om * a / cs, eta, nodes, weights, r0 / a)
                elif pipe:
                    L, ip, U, V, W, trac = _pipe_fields(family, order, k * a, om * a / cs,
                                                        rod.speed_ratio_squared, eta, nodes, weights, r0 / a)
                    check_pipe_profile(b.label, f, trac)
                else:
                    L, ip, U, V, W = excitation_dimensionless(family, order, k * a, om * a / cs,
                                                              rod.speed_ratio_squared, nodes, weights,
                                                              [r0 / a])
                s = 1.0 if ip > 0 else -1.0
                if s * cg < 0 and abs(cg) > 1e-6 * cs:
                    raise TracerError(f"{b.label} at {f!r} Hz: the power flux and the group velocity "
                                      f"({cg!r} m/s) disagree in sign")
                power = 0.5 * om * mu * a * theta * abs(ip)  # W per (m of amplitude)^2
                # the load's work on the launched wave (its mirror if backward: u_z -> -u_z)
                work = {"longitudinal": 2 * om * s * L, "flexural": 1j * om * L,
                        "torsional": 1j * om * L / a}[family]
                alpha = factor * work / (4 * power)
                if family == "torsional":
                    u = (0.0, alpha * V[0], 0.0)
                else:
                    u = (alpha * U[0] * cm, alpha * V[0] * sm, alpha * s * 1j * W[0] * cm)
                rows.append((f, b.mode, b.label, s * k, abs(cg), u))
                bar.advance()
    rows.sort(key=lambda row: (row[0], row[1]))
    return Excitation(np.array([r[0] for r in rows], dtype=float), np.array([r[1] for r in rows], dtype=int),
                      tuple(r[2] for r in rows), np.array([r[3] for r in rows], dtype=float),
                      np.array([r[4] for r in rows], dtype=float),
                      np.array([r[5] for r in rows], dtype=complex).reshape(-1, 3), family, order, bool(end))


def _pipe_torsional(x, w, eta, nodes, weights, rho0):
    """excitation_dimensionless for a pipe's T(0,n), from its closed-form shape, with the
    power integral by Gauss-Legendre quadrature across the wall."""
    from ._pipe import torsional_shape_dimensionless

    rq, wq = section_quadrature(x, w, eta)
    n = rq.size
    r = np.concatenate([rq, np.asarray(nodes, dtype=float), [rho0]])
    V, _, s_tz = torsional_shape_dimensionless(x, w, eta, r)
    power = float(np.sum(wq * V[:n] * s_tz[:n]))
    load = float(np.sum(np.asarray(weights) * V[n:-1]))
    zero = np.zeros(1)
    return load, power, zero, V[-1:], zero


def _pipe_fields(family, m, x, w, ratio, eta, nodes, weights, rho0):
    """excitation_dimensionless for a pipe's L(0,n) or F(1,n), from its mode shape
    (:mod:`pochhammer._pipe_shapes`; F(1,1) near the origin in mpmath), with the power
    integral by Gauss-Legendre quadrature across the wall, and the profile's traction
    residual."""
    from ._pipe_shapes import _at_root, _combine, _traction_residual

    rq, wq = section_quadrature(x, w, eta)
    n, nn = rq.size, len(nodes)
    r = np.concatenate([rq, np.asarray(nodes, dtype=float), [rho0, eta, 1.0]])

    def inner(m, x, w, ratio, eta, rr):
        f, lam, rows = _combine(m, x, w, ratio, eta, rr)
        return (*integrals_of(f, family, m, x, lam, wq, np.asarray(weights), n, nn, 1),
                _traction_residual(_stresses(f, m, x, lam), rows))

    load, power, U, V, W, trac = _at_root(inner, m, x, w, ratio, eta, r)
    return float(load), float(power), to_floats(U), to_floats(V), to_floats(W), float(trac)


def _check_load_family(family, order):
    if family not in LOADS:
        raise ValueError(f"family={family!r} must be 'longitudinal', 'torsional' or 'flexural'")
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)):
        raise ValueError(f"order={order!r} must be an integer")
    if family == "flexural" and order != 1:
        raise ValueError(f"order={order!r}: a net lateral force excites only the flexural modes of "
                         "order 1 (F(1,n)); give order=1")
    if family != "flexural" and order != 0:
        raise ValueError(f"order={order!r}: {family} modes have order 0")
    return family, int(order)
