"""One DEM run: the study's row at d = 1.05R, calibrated, a 120 kHz burst, far-end velocity."""

import matplotlib

matplotlib.use("Agg")  # a script without a screen; leave this out in a notebook
import matplotlib.pyplot as plt  # noqa: E402

import dem  # noqa: E402
import pochhammer as ph  # noqa: E402

rod, length = ph.PAPER_ROD, 1.0                    # the study's rod, 1 m long
cal = dem.calibrate(rod, 1.05, length=length)      # K_n so that the tensile E_DEM = E
print(f"calibrated K_n = {cal.contact_stiffness:.6g} N/m, E_DEM = {cal.youngs_modulus_dem / 1e9:.2f} GPa")
scene = dem.study_row(rod, 1.05, length=length, contact_stiffness=cal.contact_stiffness)
print(scene.describe())
dt = 5e-8                                          # the study's step; the limit is:
print(f"stability limit: {dem.critical_timestep(scene):.4g} s")
scene = scene.with_(excitations=(dem.tone_burst_force(0, 120e3, dt),))
result = dem.simulate(scene, duration=1.5e-3, dt=dt)
v = result.signal(1)                               # sensors: far-end displacement, velocity
print(f"peak far-end velocity: {abs(v).max():.4g} m/s")
result.to_csv("far_end.csv")
result.plot(index=1)
plt.savefig("dem_one_run.png", dpi=100)
