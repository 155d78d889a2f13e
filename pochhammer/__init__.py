"""pochhammer: guided elastic waves in solid rods.

The Pochhammer-Chree root tracer for the longitudinal L(0,n), torsional T(0,n) and
flexural F(m,n) modes: every branch, phase and group velocity, frequencies at given
wavenumbers and zero-group-velocity points, mode shapes, energy velocity and the modes'
excitation by a load, with mpmath as the high-precision check.

``import pochhammer`` is light: the compiled tracer (Numba) and SciPy's root finders are
loaded when a function that needs them is first used. The study pipeline, the benchmarks
and the command line live in the subpackages :mod:`pochhammer.study` and
:mod:`pochhammer.bench` and in :mod:`pochhammer.cli`; they are the only code that uses
``pochhammer``, ``signals`` and ``dem`` together.

>>> import pochhammer
>>> curves = pochhammer.dispersion(pochhammer.PAPER_ROD, [50e3, 100e3, 150e3])
"""

from importlib import import_module
from typing import TYPE_CHECKING

from ._pipe import Pipe
from ._rod import Rod
from .knak2022 import ROD as PAPER_ROD

if TYPE_CHECKING:  # what the lazy names below resolve to (for type checkers and the API docs)
    from ._api import (FAMILIES, cutoff_frequencies, dispersion, frequencies_at, group_velocity,
                       modes_at, phase_velocity, zgv_points)
    from ._bar import bar_factors
    from ._determinant import determinant
    from ._excitation import LOADS, Excitation, excitation
    from ._results import Branch, DispersionCurves, ModeSet, ZGVPoints
    from ._shapes import ModeShape
    from ._tracer import RTOL, TracerError

__all__ = [
    "Rod", "Pipe", "PAPER_ROD", "determinant", "modes_at", "dispersion", "phase_velocity",
    "group_velocity", "cutoff_frequencies", "frequencies_at", "zgv_points", "FAMILIES",
    "DispersionCurves", "Branch", "ModeSet", "ZGVPoints", "ModeShape", "TracerError", "RTOL",
    "bar_factors", "excitation", "Excitation", "LOADS",
]

__version__ = "0.1.0"

# public name -> the private module that defines it (imported on first use)
_LAZY = {
    "determinant": "._determinant",
    "modes_at": "._api", "dispersion": "._api", "phase_velocity": "._api",
    "group_velocity": "._api", "cutoff_frequencies": "._api", "frequencies_at": "._api",
    "zgv_points": "._api", "FAMILIES": "._api",
    "DispersionCurves": "._results", "Branch": "._results", "ModeSet": "._results",
    "ZGVPoints": "._results", "ModeShape": "._shapes",
    "TracerError": "._tracer", "RTOL": "._tracer", "bar_factors": "._bar",
    "excitation": "._excitation", "Excitation": "._excitation", "LOADS": "._excitation",
}


def __getattr__(name):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
        globals()[name] = value  # later look-ups skip this function
        return value
    raise AttributeError(f"module 'pochhammer' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
