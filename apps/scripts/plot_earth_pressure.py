"""Earth pressure on the wall: sigma'_h(z) from the contact forces and from the wall-face stress
against K sigma'_v, and the thrust coefficient against the wall displacement."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
s = json.load(open(os.path.join(d, "summary.json")))
p = read_csv(os.path.join(d, "wall_pressure.csv"))
t = read_csv(os.path.join(d, "thrust.csv"))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
kpa = lambda v: [x / 1e3 for x in v]
a1.plot(kpa(p["sigma_h_contact"]), p["depth"], "o-", ms=3, label="contact forces")
a1.plot(kpa(p["sigma_h_stress"]), p["depth"], "s-", ms=3, label="wall-face stress")
a1.plot(kpa(p["sigma_h_reference"]), p["depth"], "k--", label="K sigma'_v (%s)" % s["k_reference_name"])
a1.invert_yaxis()
a1.set_xlabel("sigma'_h [kPa]")
a1.set_ylabel("depth [m]")
a1.set_title("%s: K = %.3f (contact), %.3f (stress), ref %.3f" %
             (s["mode"], s["k_contact"], s["k_stress"], s["k_reference"]), fontsize=9)
a1.grid(alpha=0.3)
a1.legend(fontsize=8)
h = 1.0
if t["wall_displacement"]:
    a2.plot(t["wall_displacement"], t["k_contact"], "-", label="contact forces")
    a2.plot(t["wall_displacement"], t["k_stress"], "-", label="wall-face stress")
a2.axhline(s["k_reference"], color="k", ls="--", label="reference")
a2.set_xlabel("wall displacement [m]")
a2.set_ylabel("K = 2P / (gamma' H^2)")
a2.grid(alpha=0.3)
a2.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(d, "earth_pressure.png"), dpi=120)
