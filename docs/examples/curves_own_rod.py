"""Dispersion curves for a rod of your own: an aluminium rod of 20 mm diameter."""

import matplotlib

matplotlib.use("Agg")  # a script without a screen; leave this out in a notebook
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pochhammer as ph  # noqa: E402

rod = ph.Rod(radius=10e-3, density=2700.0, youngs_modulus=70e9, poisson_ratio=0.33)
curves = ph.dispersion(rod, np.linspace(0.0, 400e3, 201))
for branch in curves.branches:
    print(f"{branch.label}: cutoff {branch.cutoff_hz / 1e3:7.2f} kHz, {branch.wavenumber.size} roots")
curves.to_csv("aluminium_curves.csv")
curves.plot()
plt.savefig("curves_own_rod.png", dpi=100)
print("L(0,1) group velocity at 100 kHz:", round(float(ph.group_velocity(rod, [100e3])[0]), 1), "m/s")
