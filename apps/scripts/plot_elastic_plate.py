"""Water column on a clamped elastic plate: mid-span deflection and contact force against time,
the deflection profile of the top face against the FE reference, and the time-averaged load
along the plate against q = W / L."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
ts = read_csv(os.path.join(d, "timeseries.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
prof = read_csv(os.path.join(d, "plate_profile.csv"))
load = read_csv(os.path.join(d, "plate_load.csv"))
t = ts["time"]
fig, (ax1, ax2, ax3, ax4) = plt.subplots(4, 1, figsize=(7, 11))

ax1.plot(t, [1e3 * w for w in ts["mid_deflection"]], "-", lw=1, label="coupled FE-SPH")
ax1.axhline(1e3 * s["reference_deflection"], color="k", ls="--", label="Timoshenko")
ax1.axhline(1e3 * s["fe_reference_deflection"], color="g", ls=":", label="FE, uniform q")
ax1.axhline(1e3 * s["mid_deflection"], color="C1", lw=1, label="plateau mean")
ax1.set_xlabel("time [s]")
ax1.set_ylabel("mid-span deflection [mm]")
ax1.set_title("Plate under water: deflection error %.2f%%, contact force error %.2f%%" %
              (100 * s["errors"]["deflection_rel"], 100 * s["errors"]["contact_force_rel"]))
ax1.grid(alpha=0.3)
ax1.legend(fontsize=8)

w = s["water_weight"]
ax2.plot(t, [f / w for f in ts["contact_force"]], "-", lw=0.5, alpha=0.6, label="per step")
ax2.axhline(s["contact_force"] / w, color="C1", lw=1, label="plateau mean")
ax2.axhline(1.0, color="k", ls="--", label="water weight")
ax2.set_xlabel("time [s]")
ax2.set_ylabel("contact force / water weight [-]")
ax2.grid(alpha=0.3)
ax2.legend(fontsize=8)

ax3.plot(prof["x"], [1e3 * v for v in prof["deflection"]], "-", label="coupled, last step")
ax3.plot(prof["x"], [1e3 * v for v in prof["fe_reference"]], "k--", label="FE, uniform q")
ax3.invert_yaxis()
ax3.set_xlabel("x [m]")
ax3.set_ylabel("deflection of the top face [mm]")
ax3.grid(alpha=0.3)
ax3.legend(fontsize=8)

if load:
    ax4.plot(load["x"], [p / 1e3 for p in load["pressure"]], "-", label="contact load, mean")
    ax4.plot(load["x"], [p / 1e3 for p in load["q"]], "k--", label="q = W / L")
ax4.set_xlabel("x [m]")
ax4.set_ylabel("load on the top face [kPa]")
ax4.grid(alpha=0.3)
ax4.legend(fontsize=8)

fig.tight_layout()
fig.savefig(os.path.join(d, "elastic_plate.png"), dpi=120)
