"""Saturated column: effective stresses and pore pressure against height, SPH against the
hydrostatic / geostatic references."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
p = read_csv(os.path.join(d, "profile.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
fig, ax = plt.subplots(figsize=(5.5, 5))
ax.plot([-v / 1e3 for v in p["sigma_v"]], p["y"], ".", ms=2, label="-sigma'_v SPH")
ax.plot([-v / 1e3 for v in p["sigma_h"]], p["y"], ".", ms=2, label="-sigma'_h SPH")
ax.plot([v / 1e3 for v in p["pore_pressure"]], p["y"], ".", ms=2, label="pore pressure SPH")
pairs = sorted(zip(p["y"], p["sigma_v_reference"], p["sigma_h_reference"], p["p_reference"]))
for col, lab, sty in ((1, "sigma'_v reference", "k-"), (2, "sigma'_h reference", "k--"),
                      (3, "hydrostatic", "k:")):
    sign = 1 if col == 3 else -1
    ax.plot([sign * r[col] / 1e3 for r in pairs], [r[0] for r in pairs], sty, lw=1, label=lab)
e = s["errors"]
ax.set_title("errors: p %.2f%%, sigma'_v %.2f%%, sigma'_h %.2f%%" %
             (100 * e["pwp_rel_l2"], 100 * e["sigma_v_rel_l2"], 100 * e["sigma_h_rel_l2"]),
             fontsize=9)
ax.set_xlabel("stress / pressure [kPa]")
ax.set_ylabel("y [m]")
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(d, "saturated_column.png"), dpi=120)
