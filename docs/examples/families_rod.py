"""Every family of a steel rod: flexural F(1,n) and F(2,n) curves, a ZGV point, T(0,n),
and the mode shape of F(1,1) with its energy velocity."""

import matplotlib

matplotlib.use("Agg")  # a script without a screen; leave this out in a notebook
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pochhammer as ph  # noqa: E402

rod = ph.Rod(radius=10e-3, density=7850.0, youngs_modulus=200e9, poisson_ratio=0.29)
f = np.linspace(0.0, 300e3, 301)
flex = ph.dispersion(rod, f, family="flexural", order=1)
for b in flex.branches:
    print(f"{b.label}: cutoff {b.cutoff_hz / 1e3:7.2f} kHz")
cut, why = ph.cutoff_frequencies(rod, 3, family="flexural", order=2, with_factors=True)
print("F(2,n) cutoffs (kHz):", ", ".join(f"{c / 1e3:.2f} ({w})" for c, w in zip(cut, why)))
z = ph.zgv_points(rod, fmax=300e3, family="flexural", order=2)
print("ZGV:", ", ".join(f"{lab} at {fz / 1e3:.3f} kHz, k = {k:.2f} rad/m"
                        for lab, fz, k in zip(z.label, z.frequency, z.wavenumber)))
tors = ph.modes_at(rod, 400e3, family="torsional")
print("T(0,n) at 400 kHz, phase velocity (m/s):", np.round(tors.phase_velocity, 1))
m = ph.modes_at(rod, 50e3, family="flexural", order=1)
print("F(1,1) at 50 kHz: group", round(float(m.group_velocity[-1]), 3), "m/s, energy",
      round(float(m.energy_velocity[-1]), 3), "m/s")

fig, ax = plt.subplots(2, 2, figsize=(10, 7))
flex.plot(ax[:, 0], max_speed=12e3)
ax[0, 0].set_title("F(1,n)")
shape = m.mode_shape(len(m) - 1)
shape.plot(ax[:, 1])
fig.tight_layout()
fig.savefig("families_rod.png", dpi=90)
