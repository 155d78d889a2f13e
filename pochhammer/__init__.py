"""pochhammer: guided longitudinal waves in solid elastic rods.

The Pochhammer-Chree root tracer for the longitudinal modes L(0,n): every branch,
phase and group velocity, with mpmath as the high-precision check.

>>> import pochhammer
>>> curves = pochhammer.dispersion(pochhammer.PAPER_ROD, [50e3, 100e3, 150e3])
"""

from ._api import cutoff_frequencies, dispersion, group_velocity, modes_at, phase_velocity
from ._determinant import determinant
from ._results import Branch, DispersionCurves, ModeSet
from ._rod import PAPER_ROD, Rod
from ._tracer import RTOL, TracerError

__all__ = [
    "Rod", "PAPER_ROD", "determinant", "modes_at", "dispersion", "phase_velocity",
    "group_velocity", "cutoff_frequencies", "DispersionCurves", "Branch", "ModeSet",
    "TracerError", "RTOL",
]

__version__ = "0.1.0"
