"""An RSS table for spacings of your own (K_n calibrated at each), against theory."""

import matplotlib

matplotlib.use("Agg")  # a script without a screen; leave this out in a notebook
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import pochhammer as ph  # noqa: E402
import signals as sg  # noqa: E402
from dem import calibrate  # noqa: E402
from pochhammer.study import StudyConfig, model_velocities  # noqa: E402

cfg = StudyConfig(spacings=(0.8, 0.9, 1.0, 1.1), frequencies=(60e3, 80e3, 100e3, 120e3, 140e3),
                  stiffness="calibrated", search=False)  # the study's rod, length, dt, bursts
theory = ph.group_velocity(cfg.rod, cfg.frequencies)     # L(0,1) c_g, m/s
rss = []
print(f"{'d/R':>5} {'RSS (m/s)^2':>12}")
for s in cfg.spacings:
    kn = calibrate(cfg.rod, s, length=cfg.length).contact_stiffness
    v = model_velocities(cfg, s, kn).velocities_m_s      # m/s, NaN where not measured
    rss.append(sg.rss(np.asarray(v), theory))
    print(f"{s:5.2f} {rss[-1]:12.4g}")
plt.semilogy(cfg.spacings, rss, "o-")
plt.xlabel("spacing d / R")
plt.ylabel("RSS against L(0,1) $c_g$ ((m/s)$^2$)")
plt.savefig("rss_table_own_spacings.png", dpi=100)
