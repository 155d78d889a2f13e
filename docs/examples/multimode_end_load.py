"""Every mode an end load sends down a rod: a 500 kHz pulse on the study's steel rod.

Above L(0,3)'s cutoff (406 kHz) three modes propagate: three packets arrive, each where
its group velocity says, with the weight the load gives each mode. A Gaussian window
keeps the band (about 420-580 kHz) off the cutoffs, where the sum of propagating modes
is only approximate (the result would say so: ``ok``).
"""

import matplotlib

matplotlib.use("Agg")  # a script without a screen; leave this out in a notebook
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pochhammer as ph  # noqa: E402
import signals as sg  # noqa: E402

rod = ph.PAPER_ROD                              # steel, a = 5.1 mm
dt, n, f0, z = 2e-8, 30000, 500e3, 1.0
t = np.arange(n) * dt
sigma = 3 / f0                                  # Gaussian window, s; centred at 6 sigma
force = np.exp(-0.5 * ((t - 6 * sigma) / sigma) ** 2) * np.sin(2 * np.pi * f0 * (t - 6 * sigma))
# 1 N peak, uniform over the end
r = sg.multimode_response(force, dt=dt, rod=rod, distance=z)   # axial surface velocity

print(f"sensor {z} m from the loaded end, axial velocity at the surface")
print("mode     peak (m/s)   arrives (us)   theory: pulse centre + z/c_g (us)")
for label, part in r.modes.items():
    env = sg.envelope(part)
    fr = np.fft.rfftfreq(n, dt)
    f_peak = fr[np.argmax(np.abs(np.fft.rfft(part)))]
    cg = ph.group_velocity(rod, [f_peak], int(label[-2]))[0]
    print(f"{label}  {env.max():.3e}    {t[np.argmax(env)] * 1e6:8.2f}       "
          f"{(6 * sigma + z / cg) * 1e6:8.2f}")
print(f"ok: {r.ok}  near-cutoff share {r.near_cutoff_energy:.2g}, precursor share "
      f"{r.precursor_energy:.2g}, uncomputed top of the band {r.dropped_energy:.2g}")
r.to_csv("multimode.csv")

fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
r.plot(ax=ax)
ax[0].set_xlim(0.2, 0.5)
fig.tight_layout()
fig.savefig("multimode_end_load.png", dpi=120)
