"""signals: tone bursts, envelopes, peak-to-peak velocity, PCC and RSS (not implemented yet).

Importing it works so that the package layout is complete; it exposes nothing yet.
"""

__all__: list[str] = []
