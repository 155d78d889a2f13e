"""signals: tone bursts, envelopes, peak-to-peak velocity, PCC, RSS and theoretical signals.

SciPy-style: data first, explicit time bases, keyword-only options. Degenerate input
warns (:class:`DegenerateSignalWarning`) and returns NaN; bad parameters raise.
"""

from ._analysis import DegenerateSignalWarning, envelope, pcc, rss
from ._bursts import DEFAULT_CYCLES, burst_duration, tone_burst, tone_burst_spectrum
from ._theory import l01_wavenumber_table, theoretical_signal
from ._velocity import SEPARATION, PacketError, PeakToPeak, peak_to_peak_velocity

__all__ = ["tone_burst", "tone_burst_spectrum", "burst_duration", "DEFAULT_CYCLES", "envelope",
           "pcc", "rss", "DegenerateSignalWarning", "peak_to_peak_velocity", "PeakToPeak",
           "PacketError", "SEPARATION", "theoretical_signal", "l01_wavenumber_table"]
