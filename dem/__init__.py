"""dem: a Numba-compiled DEM particle chain for guided-wave studies in rods.

A :class:`Scene` lists its particles, interaction rule, contact law, the effects it needs,
excitations and sensors; :func:`simulate` runs only those effects, in a 1-D linear kernel
when the scene is linear (the study's), else in a planar kernel. Linear scenes also have
exact paths: impulse response + convolution, and modal superposition.
"""

from ._effects import Damping, Friction, Gravity, OverlapRemoval, ShearSpring, StrengthLimits
from ._engine import (DEFAULT_DT_FRACTION, DEMError, SimulationResult, critical_timestep,
                      impulse_responses, linear_response, modal_response, modal_signals, omega_max,
                      resolve_dt,
                      simulate)
from ._scene import (ForceHistory, GeometricContact, InteractionRange, NearestNeighbours,
                     NormalSpring, Particles, Scene, Sensor)
from ._study import (PUBLISHED_CONTACT_MODULUS, STUDY_LENGTH, STUDY_SPACINGS, Calibration,
                     TensileTest, calibrate, long_wave_modulus, properties_table, row_geometry,
                     study_row, tensile_test, tone_burst_force, burst_forces, burst_response,
                     model_stiffness, STIFFNESS_SOURCES)

__all__ = [
    "Particles", "NearestNeighbours", "InteractionRange", "GeometricContact", "NormalSpring",
    "ForceHistory", "Sensor", "Scene",
    "OverlapRemoval", "ShearSpring", "StrengthLimits", "Friction", "Damping", "Gravity",
    "simulate", "SimulationResult", "critical_timestep", "omega_max", "DEFAULT_DT_FRACTION",
    "impulse_responses", "linear_response", "modal_response", "modal_signals", "DEMError",
    "study_row", "row_geometry", "tensile_test", "TensileTest", "calibrate", "Calibration",
    "long_wave_modulus", "properties_table", "PUBLISHED_CONTACT_MODULUS", "STUDY_SPACINGS",
    "STUDY_LENGTH", "tone_burst_force", "resolve_dt", "burst_forces", "burst_response",
    "model_stiffness", "STIFFNESS_SOURCES",
]
