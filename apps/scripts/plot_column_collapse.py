"""Final particle positions of the column collapse, coloured by displacement, with the undisturbed
wedge's boundary, its fitted failure plane and the Rankine plane 45 + phi/2."""
import json
import math
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
p = read_csv(os.path.join(d, "final_particles.csv"))
fs = read_csv(os.path.join(d, "failure_surface.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
fig, ax = plt.subplots(figsize=(9, 3.6))
sc = ax.scatter(p["x"], p["y"], c=p["displacement"], s=2, cmap="viridis")
fig.colorbar(sc, ax=ax, label="displacement [m]")
w = max(p["x0"])
h = max(p["y0"])
ax.plot([0, w, w], [h, h, 0], "k--", lw=0.8, label="initial column")
bx = [x for x in fs["x0_boundary"] if x > 0]
by = [y for x, y in zip(fs["x0_boundary"], fs["y0"]) if x > 0]
ax.plot(bx, by, "r.", ms=3, label="undisturbed wedge boundary")
ang = s.get("rankine_angle_deg", 45)
if bx:
    x0 = max(bx)
    t = math.tan(math.radians(ang))
    ax.plot([x0, max(0, x0 - h / t)], [0, min(h, x0 * t)], "m-", lw=1,
            label="45 + phi/2 = %.1f deg" % ang)
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title("Column collapse: run-out %.3f m, height %.3f m, failure angle %.1f deg (initial), "
             "%.1f deg (final)" % (s.get("runout", 0), s.get("final_height", 0),
                                   s.get("failure_angle_initial_deg") or float("nan"),
                                   s.get("failure_angle_final_deg") or float("nan")), fontsize=9)
ax.legend(fontsize=7, loc="upper right")
fig.tight_layout()
fig.savefig(os.path.join(d, "column_collapse_profile.png"), dpi=130)
