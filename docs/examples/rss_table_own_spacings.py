"""An RSS table for spacings of your own (K_n calibrated at each), against theory."""

import numpy as np

import pochhammer as ph
import signals as sg
from dem import calibrate
from pochhammer.reproduce import model_velocities

rod = ph.PAPER_ROD
freqs = np.arange(60e3, 140e3 + 1, 20e3)
theory = ph.group_velocity(rod, freqs)               # L(0,1) c_g, m/s
print(f"{'d/R':>5} {'RSS (m/s)^2':>12}")
for s in (0.8, 0.9, 1.0, 1.1):
    kn = calibrate(rod, s).contact_stiffness
    v = model_velocities(rod, s, kn, freqs)["velocities_m_s"]
    print(f"{s:5.2f} {sg.rss(np.asarray(v), theory):12.4g}")
