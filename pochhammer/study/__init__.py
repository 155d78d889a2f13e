"""The study of Knak et al. (2022) reproduced and taken further (the application layer).

This subpackage, :mod:`pochhammer.bench` and :mod:`pochhammer.cli` are the only code that
uses the tracer, ``signals`` and ``dem`` together. Its steps pass frozen values:
:class:`StudyConfig` in, :class:`ModelVelocities` and :class:`ModelResult` per model,
:class:`StudyResult` out (``study.json`` is its :meth:`StudyResult.to_dict`).

>>> from pochhammer.study import StudyConfig
>>> StudyConfig().spacings
(0.95, 1.03, 1.05, 1.15)
"""

from .config import STIFFNESS_CHOICES, THEORY_DT, StudyConfig, count_interval
from .design import design_search, run_design
from .executors import DaskExecutor, SerialExecutor, make_executor
from .models import (STIFFNESS_SOURCES, ModelProperties, chain_window, band_velocities, BAND_METHODS, measure,
                     model_interactions, model_properties, model_stiffness, model_velocities,
                     properties_table, reference_velocities, rod_window, scores, signal_frequencies,
                     theory_signals)
from .pipeline import run_study, theory_velocities
from .report import (MARKER, OUTPUT_FILES, PROPERTY_COLUMNS, RSS_COLUMNS, check_out_dir, print_tables,
                     write_outputs)
from .results import (DesignPoint, ModelResult, ModelVelocities, SearchPoint, SensitivityRow, StudyError,
                      StudyResult)
from .search import METRICS, rss_at, sensitivity_rows, spacing_search

__all__ = [
    "StudyConfig", "STIFFNESS_CHOICES", "THEORY_DT", "run_study", "theory_velocities",
    "StudyResult", "ModelResult", "ModelVelocities", "SearchPoint", "SensitivityRow",
    "StudyError", "model_stiffness", "model_velocities", "properties_table", "ModelProperties",
    "measure", "STIFFNESS_SOURCES", "spacing_search", "sensitivity_rows", "rss_at",
    "make_executor", "SerialExecutor", "DaskExecutor", "print_tables", "write_outputs",
    "PROPERTY_COLUMNS", "OUTPUT_FILES", "check_out_dir", "MARKER", "RSS_COLUMNS",
    "model_properties", "model_interactions", "chain_window", "rod_window", "theory_signals",
    "reference_velocities", "scores", "METRICS", "count_interval", "design_search", "run_design",
    "DesignPoint", "signal_frequencies", "band_velocities", "BAND_METHODS",
]
