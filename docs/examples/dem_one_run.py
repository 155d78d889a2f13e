"""One DEM run: the study's row at d = 1.05R, calibrated, a 120 kHz burst, far-end velocity."""

import dem
import pochhammer as ph

rod = ph.PAPER_ROD
cal = dem.calibrate(rod, 1.05)                     # K_n so that the tensile E_DEM = E
scene = dem.study_row(rod, 1.05, contact_stiffness=cal.contact_stiffness)
print(scene.describe())
dt = 5e-8                                          # the study's step; the limit is:
print("stability limit:", dem.critical_timestep(scene), "s")
scene = scene.with_(excitations=(dem.tone_burst_force(0, 120e3, dt),))
result = dem.simulate(scene, duration=1.5e-3, dt=dt)
v = result.signal(1)                               # sensors: far-end displacement, velocity
print("peak far-end velocity:", abs(v).max(), "m/s")
result.to_csv("far_end.csv")
