"""signals: tone bursts, envelopes, velocity extractors, PCC, RSS, theoretical and multi-mode
signals, propagation and dispersion correction, records in and out.

SciPy-style: data first, explicit time bases, keyword-only options. Degenerate input
warns (:class:`DegenerateSignalWarning`) and returns NaN; bad parameters raise.
"""

from ._analysis import DegenerateSignalWarning, envelope, fast_fft_length, pcc, rss
from ._bursts import (BAND_LEVEL, DEFAULT_CYCLES, burst_band, burst_duration, tone_burst,
                      tone_burst_spectrum)
from ._group_delay import BandVelocity, group_delay_velocity, ridge_velocity
from ._io import TIME_COLUMN, Record, read_csv
from ._multimode import COMPONENTS, DELAY_TAPER, QUANTITIES, MultiModeResponse, multimode_response
from ._propagate import (DEFAULT_PAD_FACTOR, MAX_AMPLITUDE_FACTOR, MAX_DROPPED_ENERGY, MAX_LOST_ENERGY,
                         mean_stress_from_surface_strain, propagate)
from ._theory import WavenumberTable, l01_wavenumber_table, theoretical_signal, theoretical_signals
from ._velocity import (SEPARATION, SPEED_MARGIN, PacketError, PeakToPeak, peak_to_peak_velocity,
                        speed_window)

__all__ = ["tone_burst", "tone_burst_spectrum", "burst_duration", "DEFAULT_CYCLES", "envelope",
           "pcc", "rss", "DegenerateSignalWarning", "peak_to_peak_velocity", "PeakToPeak",
           "PacketError", "SEPARATION", "theoretical_signal", "theoretical_signals",
           "l01_wavenumber_table", "WavenumberTable", "fast_fft_length", "burst_band", "BAND_LEVEL",
           "speed_window", "SPEED_MARGIN", "propagate", "MAX_DROPPED_ENERGY", "MAX_LOST_ENERGY",
           "DEFAULT_PAD_FACTOR", "Record", "read_csv", "TIME_COLUMN", "BandVelocity",
           "group_delay_velocity", "ridge_velocity",
           "mean_stress_from_surface_strain", "MAX_AMPLITUDE_FACTOR", "multimode_response",
           "MultiModeResponse", "QUANTITIES", "COMPONENTS", "DELAY_TAPER"]
