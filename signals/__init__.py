"""signals: tone bursts (envelopes, peak-to-peak velocity, PCC and RSS are to come)."""

from ._bursts import DEFAULT_CYCLES, tone_burst

__all__ = ["tone_burst", "DEFAULT_CYCLES"]
