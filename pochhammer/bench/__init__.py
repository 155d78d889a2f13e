"""Benchmarks that print tables: what accuracy costs in the tracer and in the DEM chain.

``pochhammer bench tracer`` (:func:`run_tracer_benchmark`) and ``pochhammer bench dem``
(:func:`run_dem_benchmark`). Part of the application layer: they use the tracer, ``dem``
and ``signals`` together, and write a file only when given its path.
"""

from importlib import import_module
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # loaded on first use (they import Numba kernels and SciPy's optimizers)
    from .dem import run_dem_benchmark
    from .tracer import run_tracer_benchmark

__all__ = ["run_tracer_benchmark", "run_dem_benchmark"]

_LAZY = {"run_tracer_benchmark": ".tracer", "run_dem_benchmark": ".dem"}


def __getattr__(name):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module 'pochhammer.bench' has no attribute {name!r}")
