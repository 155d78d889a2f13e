"""Every number of the study the package reproduces, with where it comes from.

Knak, Nitka, Wojtczak, Rucka, "Modelling of Longitudinal Elastic Wave Propagation in a
Steel Rod Using the Discrete Element Method", *Materials* 15 (2022) 2738,
doi:10.3390/ma15082738 (open access). Equation and table numbers below are the paper's;
where a number is stated in the text (material data, simulation settings) it says so.

This module is data only: the tracer, ``dem`` and ``signals`` never read it; the study
pipeline (:mod:`pochhammer.study`), the benchmarks and the command line pass these numbers
to them as arguments, so a study of another rod changes nothing but its inputs.

Examples
--------
>>> from pochhammer import knak2022
>>> knak2022.SPACINGS
(0.95, 1.03, 1.05, 1.15)
>>> knak2022.published_contact_modulus(1.03)
660000000000.0
"""

from __future__ import annotations

from ._rod import Rod

__all__ = ["ROD", "LENGTH", "SPACINGS", "PARTICLE_COUNTS", "PUBLISHED_CONTACT_MODULUS",
           "TABLE1_YOUNGS_MODULUS_DEM", "TABLE2_RSS", "DT", "DURATION", "FREQUENCIES", "CYCLES",
           "published_contact_modulus"]

#: The steel rod (the paper's material data, stated in its text): D = 10.2 mm, rho = 7850.66 kg/m^3,
#: E = 208.72 GPa, nu = 0.3.
ROD = Rod(radius=5.1e-3, density=7850.66, youngs_modulus=208.72e9, poisson_ratio=0.3)
#: Rod length l, m (material data).
LENGTH = 1.0
#: Centre spacings d of the particle row, in units of the particle radius R = D/2 (Table 1).
SPACINGS = (0.95, 1.03, 1.05, 1.15)
#: Particle counts of the row for each spacing (Table 1): N = floor(l/d) + 1.
PARTICLE_COUNTS = {0.95: 207, 1.03: 191, 1.05: 187, 1.15: 171}
#: The contact parameter of each spacing (Table 1). Printed with the unit N/m, the values
#: reproduce the paper's own moduli only when read as a contact modulus E_c (Pa) with
#: K_n = E_c 2 R_A R_B / (R_A + R_B) = E_c R (Eq. 8); the package reads them so.
PUBLISHED_CONTACT_MODULUS = {0.95: 2.3e11, 1.03: 6.6e11, 1.05: 6.4e11, 1.15: 6.0e11}
#: E_DEM the paper reports for 0.95R (Table 1), Pa. (Nearest neighbours with the published
#: E_c give about 69.6 GPa; see the study page of the docs.)
TABLE1_YOUNGS_MODULUS_DEM = {0.95: 207.30e9}
#: RSS of each model against the Pochhammer-Chree group velocity over the 11 frequencies
#: (Table 2), (m/s)^2. The paper gives no value for 1.15R.
TABLE2_RSS = {"FEM": 6056.0, 0.95: 11_694_645.0, 1.03: 22_436.0, 1.05: 61_084.0}
#: Time step of the explicit integration, s, and the simulated time, s (simulation
#: settings; no damping).
DT = 5e-8
DURATION = 1.5e-3
#: Burst centre frequencies, Hz: 50 to 150 kHz in 10 kHz steps (simulation settings).
FREQUENCIES = tuple(float(f) for f in range(50_000, 150_001, 10_000))
#: Cycles of the Hann-windowed sine burst applied to the first particle (simulation
#: settings); the sensor is the last particle.
CYCLES = 5


def published_contact_modulus(spacing_over_radius: float, *, rod=None,
                              name: str = "spacing_over_radius") -> float:
    """The paper's contact modulus E_c (Pa) for a listed spacing of its rod; refuses any
    other spacing, and any other ``rod`` (default: the paper's).

    This is the one place where "published stiffness needs the paper's rod and a listed
    spacing" is checked; ``name`` is the parameter the caller's user typed (the CLI passes
    ``--spacing``).
    """
    if rod is not None and rod != ROD:
        raise ValueError(f"the published contact parameters belong to the paper's steel rod; for "
                         f"rod={rod!r} only the calibrated stiffness applies (stiffness="
                         "'calibrated', on the command line --stiffness calibrated)")
    try:
        return PUBLISHED_CONTACT_MODULUS[spacing_over_radius]
    except (KeyError, TypeError):
        raise ValueError(f"{name}={spacing_over_radius!r} has no published contact "
                         f"parameter; Knak et al. (2022, Table 1) give {sorted(PUBLISHED_CONTACT_MODULUS)}"
                         " (use the calibrated stiffness for other spacings)") from None
