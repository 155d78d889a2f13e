"""The study's particle row and its calibration by a simulated tensile test.

Knak, Nitka, Wojtczak, Rucka, Materials 15 (2022) 2738: a 1 m steel rod, one row of
spheres of radius R = D/2, centre spacing d = 0.95R ... 1.15R, nearest-neighbour
interaction, overlap removal (Eq. 12), no damping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pochhammer import Rod
from pochhammer._validation import require_positive

from ._effects import Damping, OverlapRemoval
from ._engine import (_excitation_arrays, _run, _steps, impulse_responses, linear_response,
                      resolve_dt)
from ._scene import ForceHistory, NearestNeighbours, NormalSpring, Particles, Scene, Sensor

__all__ = ["STUDY_LENGTH", "STUDY_SPACINGS", "PUBLISHED_CONTACT_MODULUS", "StudyRow",
           "study_row", "row_geometry", "tensile_test", "TensileTest", "calibrate", "Calibration",
           "long_wave_modulus", "properties_table", "tone_burst_force", "burst_forces",
           "burst_response", "model_stiffness", "STIFFNESS_SOURCES"]

#: Rod length of the study, m.
STUDY_LENGTH = 1.0
#: Centre spacings of the study, in units of the particle radius R.
STUDY_SPACINGS = (0.95, 1.03, 1.05, 1.15)
#: The study's contact parameters. Printed with unit N/m, they reproduce the study's own
#: moduli only when read as a contact modulus E_c (Pa) with K_n = E_c 2R_AR_B/(R_A+R_B)
#: = E_c R (Eq. 8); the package reads them so.
PUBLISHED_CONTACT_MODULUS = {0.95: 2.3e11, 1.03: 6.6e11, 1.05: 6.4e11, 1.15: 6.0e11}


@dataclass(frozen=True)
class StudyRow:
    """Geometry and mass of the study's row for one spacing (SI units)."""

    spacing_over_radius: float
    radius: float
    spacing: float
    particle_count: int
    particle_density: float
    particle_mass: float
    length: float


def row_geometry(rod: Rod, spacing_over_radius: float, *, length: float = STUDY_LENGTH) -> StudyRow:
    """Particle count and density as the study counts them.

    Centres at 0, d, 2d, ... up to the rod length: N = floor(L/d) + 1 (207, 191, 187, 171
    for the study's spacings). rho_p makes the chain's mass equal the rod's,
    N rho_p (4/3) pi R^3 = rho pi R^2 L.
    """
    s = require_positive("spacing_over_radius", spacing_over_radius)
    if s >= 2.0:
        raise ValueError(f"spacing_over_radius={s!r} must be < 2 (neighbouring spheres must "
                         "touch or overlap)")
    length = require_positive("length", length)
    R = rod.radius
    d = s * R
    n = int(math.floor(length / d + 1e-9)) + 1
    rho_p = 3.0 * rod.density * length / (4.0 * n * R)
    return StudyRow(s, R, d, n, rho_p, rho_p * 4.0 / 3.0 * math.pi * R ** 3, length)


def study_row(rod: Rod, spacing_over_radius: float, *, contact_stiffness: float | None = None,
              contact_modulus: float | None = None, length: float = STUDY_LENGTH,
              excitations=(), sensors=None) -> Scene:
    """The study's scene: a straight row, nearest neighbours, overlap removal, no damping.

    Give ``contact_stiffness`` K_n (N/m) or ``contact_modulus`` E_c (Pa); sensors default
    to the far end's axial displacement and velocity.
    """
    g = row_geometry(rod, spacing_over_radius, length=length)
    n = g.particle_count
    particles = Particles(np.arange(n) * g.spacing, np.full(n, g.radius), np.full(n, g.particle_mass))
    if sensors is None:
        sensors = (Sensor(n - 1, "displacement"), Sensor(n - 1, "velocity"))
    return Scene(particles, NearestNeighbours(1.5 * g.spacing),
                 NormalSpring(stiffness=contact_stiffness, modulus=contact_modulus),
                 effects=(OverlapRemoval(),), excitations=tuple(excitations), sensors=tuple(sensors))


def tone_burst_force(particle: int, frequency: float, dt: float, *, cycles: int = 5,
                     amplitude: float = 1.0, direction: str = "axial"):
    """The study's excitation: a Hann-windowed sine force (N) on ``particle``, sampled
    exactly at the integration steps t_n = n dt (so no interpolation error enters)."""
    from signals import tone_burst

    f = require_positive("frequency", frequency)
    dt = require_positive("dt", dt)
    t = np.arange(int(math.ceil(cycles / f / dt)) + 2) * dt
    return ForceHistory(particle, t, tone_burst(t, f, cycles=cycles, amplitude=amplitude), direction)


def burst_forces(frequencies, dt: float, steps: int, *, cycles: int = 5) -> np.ndarray:
    """Tone-burst force samples (N, unit amplitude) at t_n = n dt, n = 0..steps, one column
    per frequency; each burst is evaluated only on its support (zero after)."""
    from signals import tone_burst

    dt = require_positive("dt", dt)
    forces = np.zeros((steps + 1, len(frequencies)))
    for k, f in enumerate(frequencies):
        m = min(steps + 1, int(math.ceil(cycles / require_positive("frequency", f) / dt)) + 2)
        forces[:m, k] = tone_burst(np.arange(m) * dt, f, cycles=cycles)
    return forces


def burst_response(scene: Scene, frequencies, *, dt: float, duration: float, cycles: int = 5):
    """Sensor signals of a linear scene for a tone burst on particle 0 at each frequency:
    (n_frequencies, steps + 1, n_sensors), by one impulse response and FFT convolution
    (exact for the integrator). A burst is zero at t = 0, so no step-0 response is needed."""
    steps = _steps(duration, dt)
    _, h = impulse_responses(scene, 0, steps=steps, dt=dt, at_step_zero=False)
    return linear_response(None, h, burst_forces(frequencies, dt, steps, cycles=cycles))


def long_wave_modulus(contact_stiffness: float, spacing: float, radius: float) -> float:
    """E_DEM = K_n d / (pi R^2) of a nearest-neighbour chain (Pa): an oracle."""
    return contact_stiffness * spacing / (math.pi * radius * radius)


@dataclass(frozen=True, eq=False)
class TensileTest:
    """Stress-strain samples of a simulated quasi-static tensile test and its fit."""

    strain: np.ndarray
    stress: np.ndarray
    youngs_modulus: float
    intercept: float
    dt: float
    steps: int


#: Tensile test defaults: final strain; number of strain levels; time of each ramp and of
#: each hold, in units of the chain's wave transit time L/c; local damping (this test only);
#: the fraction of each hold (its end) averaged as the equilibrium sample.
TENSILE_STRAIN = 1e-4
TENSILE_LEVELS = 4
TENSILE_RAMP_TRANSITS = 10.0
TENSILE_HOLD_TRANSITS = 30.0
TENSILE_DAMPING = 0.7
TENSILE_AVERAGE_FRACTION = 0.25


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
    if not isinstance(levels, (int, np.integer)) or levels < 2:
        raise ValueError(f"levels={levels!r} must be an integer >= 2 (a line needs two points)")
    p = scene.particles
    n = p.count
    span = p.positions[-1] - p.positions[0]
    R = float(p.radii.max())
    test = scene.with_(effects=tuple(scene.effects) + (Damping(local=damping),), excitations=(),
                       sensors=(Sensor(0, "contact_force"), Sensor(n - 1, "displacement")))
    dt = resolve_dt(test, dt)
    c = span / (n - 1) * math.sqrt(float(np.mean(scene.stiffness)) / float(np.mean(p.masses)))
    ramp = _steps(TENSILE_RAMP_TRANSITS * span / c, dt)
    hold = _steps(TENSILE_HOLD_TRANSITS * span / c, dt)
    steps = levels * (ramp + hold)
    vprof = np.zeros(steps + 1)
    for lv in range(levels):
        a = lv * (ramp + hold)
        vprof[a + 1:a + ramp + 1] = 1.0
    fixed = np.zeros(n, dtype=np.int64)
    fixed[0] = fixed[-1] = 1
    vfix = np.zeros(n)
    vfix[-1] = strain * span / (levels * ramp * dt)
    fext, exc_p, exc_dir = _excitation_arrays(test, dt, steps)
    out, _, _ = _run(test, fext, exc_p, exc_dir, dt, steps, 1, test.sensors, fixed, vfix, vprof)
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
    """A calibrated row: K_n such that the simulated E_DEM meets the target."""

    spacing_over_radius: float
    particle_count: int
    particle_density: float
    contact_stiffness: float
    contact_modulus: float
    youngs_modulus_dem: float
    target: float
    iterations: int


#: calibrate(): relative tolerance on the simulated E_DEM against the target.
CALIBRATION_RTOL = 1e-3


def calibrate(rod: Rod, spacing_over_radius: float, *, target: float | None = None,
              rtol: float = CALIBRATION_RTOL, length: float = STUDY_LENGTH,
              max_iterations: int = 6) -> Calibration:
    """Solve for K_n so that the simulated tensile modulus meets ``target`` (default E).

    E_DEM is proportional to K_n for linear springs, so each step rescales K_n by
    target / E_DEM and re-runs the test, until within ``rtol``.
    """
    target = rod.youngs_modulus if target is None else require_positive("target", target)
    rtol = require_positive("rtol", rtol)
    g = row_geometry(rod, spacing_over_radius, length=length)
    kn = target * math.pi * g.radius ** 2 / g.spacing  # first guess from the long-wave formula
    for it in range(1, max_iterations + 1):
        e = tensile_test(study_row(rod, spacing_over_radius, contact_stiffness=kn, length=length)).youngs_modulus
        if abs(e / target - 1.0) <= rtol:
            return Calibration(g.spacing_over_radius, g.particle_count, g.particle_density, kn,
                               kn / g.radius, e, target, it)
        kn *= target / e
    raise RuntimeError(f"calibration of spacing {spacing_over_radius}R did not reach rtol={rtol} "
                       f"in {max_iterations} tensile tests (last E_DEM={e:.6g} Pa)")


STIFFNESS_SOURCES = ("published", "calibrated")


def model_stiffness(rod: Rod, spacing_over_radius: float, source: str, *,
                    length: float = STUDY_LENGTH, modulus: bool = True):
    """K_n (N/m) of the study's row from a stiffness source, and its simulated E_DEM (Pa).

    ``source`` "published": K_n = E_c R from :data:`PUBLISHED_CONTACT_MODULUS`;
    "calibrated": K_n from :func:`calibrate`. E_DEM comes from a tensile test (for
    "calibrated", the calibration's own); with ``modulus=False`` a published row's test is
    skipped and None is returned in its place.
    """
    if source not in STIFFNESS_SOURCES:
        raise ValueError(f"source={source!r} must be one of {STIFFNESS_SOURCES}")
    if source == "calibrated":
        cal = calibrate(rod, spacing_over_radius, length=length)
        return cal.contact_stiffness, cal.youngs_modulus_dem
    if spacing_over_radius not in PUBLISHED_CONTACT_MODULUS:
        raise ValueError(f"spacing_over_radius={spacing_over_radius!r} has no published contact "
                         f"parameter; the study gives {sorted(PUBLISHED_CONTACT_MODULUS)}")
    kn = PUBLISHED_CONTACT_MODULUS[spacing_over_radius] * rod.radius
    if not modulus:
        return kn, None
    scene = study_row(rod, spacing_over_radius, contact_stiffness=kn, length=length)
    return kn, tensile_test(scene).youngs_modulus


def properties_table(rod: Rod, spacings=STUDY_SPACINGS, *, length: float = STUDY_LENGTH) -> list[dict]:
    """The study's properties table: per spacing and stiffness source, particle count,
    rho_p, K_n, E_c and the simulated E_DEM (with the long-wave oracle beside it)."""
    rows = []
    for s in spacings:
        g = row_geometry(rod, s, length=length)
        for source in ("calibrated", "published"):
            if source == "published" and s not in PUBLISHED_CONTACT_MODULUS:
                continue
            kn, e = model_stiffness(rod, s, source, length=length)
            rows.append(dict(spacing_over_radius=s, stiffness_source=source,
                             particle_count=g.particle_count, particle_density=g.particle_density,
                             contact_stiffness=kn, contact_modulus=kn / g.radius, youngs_modulus_dem=e,
                             youngs_modulus_long_wave=long_wave_modulus(kn, g.spacing, g.radius)))
    return rows
