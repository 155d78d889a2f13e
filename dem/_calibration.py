"""Calibration of a row's contact stiffness by a simulated quasi-static tensile test.

The test is a scene like any other: the first particle :class:`Held`, the last driven by
a :class:`PrescribedVelocity` in ramps and holds, local :class:`Damping` to settle each
hold, run by the public :func:`simulate`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pochhammer import Rod
from pochhammer.checks import require_integer, require_positive

from ._effects import Damping, Held, PrescribedVelocity
from ._row import row_geometry, study_row
from ._scene import Scene, Sensor
from ._simulation import DEMError, _steps, simulate
from ._stability import resolve_dt

__all__ = ["TensileTest", "tensile_test", "Calibration", "CalibrationError", "calibrate",
           "long_wave_modulus", "TENSILE_STRAIN", "TENSILE_LEVELS", "TENSILE_DAMPING",
           "CALIBRATION_RTOL"]

#: Tensile test defaults: final strain; number of strain levels; time of each ramp and of
#: each hold, in units of the chain's wave transit time L/c; local damping (this test only);
#: the fraction of each hold (its end) averaged as the equilibrium sample.
TENSILE_STRAIN = 1e-4
TENSILE_LEVELS = 4
TENSILE_RAMP_TRANSITS = 10.0
TENSILE_HOLD_TRANSITS = 30.0
TENSILE_DAMPING = 0.7
TENSILE_AVERAGE_FRACTION = 0.25
#: calibrate(): relative tolerance on the simulated E_DEM against the target.
CALIBRATION_RTOL = 1e-3


class CalibrationError(DEMError):
    """The calibration did not reach its tolerance in the iterations allowed."""


def long_wave_modulus(contact_stiffness: float, spacing: float, radius: float) -> float:
    """E_DEM = K_n d / (pi R^2) of a nearest-neighbour chain (Pa): an oracle."""
    return contact_stiffness * spacing / (math.pi * radius * radius)


@dataclass(frozen=True, eq=False)
class TensileTest:
    """Stress-strain samples of a simulated quasi-static tensile test and its fit.

    strain (dimensionless) and stress (Pa) per hold; youngs_modulus (Pa) and intercept
    (Pa) of their least-squares line; dt (s) and steps of the run.
    """

    strain: np.ndarray
    stress: np.ndarray
    youngs_modulus: float
    intercept: float
    dt: float
    steps: int


def tensile_test(scene: Scene, *, strain: float = TENSILE_STRAIN, levels: int = TENSILE_LEVELS,
                 damping: float = TENSILE_DAMPING, dt: float | None = None) -> TensileTest:
    """Quasi-static tensile test: the first particle held, the last pulled in ``levels``
    equal steps up to ``strain``, each ramp followed by a hold in which local damping
    settles the chain. One stress-strain sample per hold; E_DEM is the slope of their
    least-squares line.

    Stress is the reaction force on the held particle over the rod section pi R^2; strain
    is the end displacement over the distance between the end centres. Damping is added
    for this test only (the scene itself is not changed).
    """
    strain = require_positive("strain", strain)
    levels = require_integer("levels", levels, minimum=2)  # a line needs two points
    p = scene.particles
    n = p.count
    span = p.positions[-1] - p.positions[0]
    R = float(p.radii.max())
    probe = scene.with_(effects=tuple(scene.effects) + (Damping(local=damping),), excitations=())
    dt = resolve_dt(probe, dt)
    c = span / (n - 1) * math.sqrt(float(np.mean(scene.stiffness)) / float(np.mean(p.masses)))
    ramp = _steps(TENSILE_RAMP_TRANSITS * span / c, dt)
    hold = _steps(TENSILE_HOLD_TRANSITS * span / c, dt)
    steps = levels * (ramp + hold)
    # the pull: speed during each ramp's steps, zero in the holds, as samples at t_n = n dt
    profile = np.zeros(steps + 1)
    for lv in range(levels):
        a = lv * (ramp + hold)
        profile[a + 1:a + ramp + 1] = 1.0
    speed = strain * span / (levels * ramp * dt)
    pull = PrescribedVelocity(n - 1, np.arange(steps + 1) * dt, speed * profile)
    test = probe.with_(effects=probe.effects + (Held((0,)), pull),
                       sensors=(Sensor(0, "contact_force"), Sensor(n - 1, "displacement")))
    out = simulate(test, duration=steps * dt, dt=dt).data
    if out.shape[0] != steps + 1:  # duration/dt rounding must give back the same step count
        raise DEMError(f"tensile test ran {out.shape[0] - 1} steps, expected {steps}")
    eps, sig = [], []
    navg = max(1, int(TENSILE_AVERAGE_FRACTION * hold))
    for lv in range(levels):
        end = (lv + 1) * (ramp + hold)
        eps.append(out[end - navg:end + 1, 1].mean() / span)
        sig.append(out[end - navg:end + 1, 0].mean() / (math.pi * R * R))
    eps, sig = np.asarray(eps), np.asarray(sig)
    slope, icpt = np.polyfit(eps, sig, 1)
    return TensileTest(eps, sig, float(slope), float(icpt), dt, steps)


@dataclass(frozen=True)
class Calibration:
    """A calibrated row: K_n (N/m) such that the simulated E_DEM (Pa) meets the target (Pa);
    E_c = K_n / R (Pa); the particle density in kg/m^3."""

    spacing_over_radius: float
    particle_count: int
    particle_density: float
    contact_stiffness: float
    contact_modulus: float
    youngs_modulus_dem: float
    target: float
    iterations: int


def calibrate(rod: Rod, spacing_over_radius: float, *, length: float, target: float | None = None,
              rtol: float = CALIBRATION_RTOL, max_iterations: int = 6) -> Calibration:
    """Solve for K_n so that the simulated tensile modulus of the row meets ``target``
    (default the rod's E, Pa); ``length`` is the rod length, m.

    E_DEM is proportional to K_n for linear springs, so each step rescales K_n by
    target / E_DEM and re-runs the test, until within ``rtol``. Raises
    :class:`CalibrationError` if ``max_iterations`` tests do not get there.
    """
    target = rod.youngs_modulus if target is None else require_positive("target", target)
    rtol = require_positive("rtol", rtol)
    max_iterations = require_integer("max_iterations", max_iterations, minimum=1)
    g = row_geometry(rod, spacing_over_radius, length=length)
    kn = target * math.pi * g.radius ** 2 / g.spacing  # first guess from the long-wave formula
    for it in range(1, max_iterations + 1):
        e = tensile_test(study_row(rod, spacing_over_radius, contact_stiffness=kn,
                                   length=length)).youngs_modulus
        if abs(e / target - 1.0) <= rtol:
            return Calibration(g.spacing_over_radius, g.particle_count, g.particle_density, kn,
                               kn / g.radius, e, target, it)
        kn *= target / e
    raise CalibrationError(f"calibration of spacing {spacing_over_radius}R did not reach rtol={rtol} "
                           f"in {max_iterations} tensile tests (last E_DEM={e:.6g} Pa)")
