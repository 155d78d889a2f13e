"""dem: a Numba-compiled DEM particle chain (not implemented yet; see the issue tracker).

Importing it works so that the package layout is complete; it exposes nothing yet.
"""

__all__: list[str] = []
