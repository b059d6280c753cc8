"""Vertical and horizontal effective stress against depth, SPH particles against the profile."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
p = read_csv(os.path.join(d, "stress_profile.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot([-v / 1e3 for v in p["sigma_yy"]], p["y"], ".", ms=2, label="-sigma'_v SPH")
ax.plot([-v / 1e3 for v in p["sigma_xx"]], p["y"], ".", ms=2, label="-sigma'_h SPH")
pairs = sorted(zip(p["y"], p["sigma_v_reference"], p["sigma_h_reference"]))
ax.plot([-v / 1e3 for _, v, _ in pairs], [y for y, _, _ in pairs], "k-", lw=1, label="rho g (H - y)")
ax.plot([-h / 1e3 for _, _, h in pairs], [y for y, _, _ in pairs], "k--", lw=1,
        label="K0 rho g (H - y), K0 = %.3f" % s["k0_reference"])
ax.set_xlabel("compressive stress [kPa]")
ax.set_ylabel("y [m]")
ax.set_title("Geostatic: errors v %.2f%%, h %.2f%%, K(mid) %.3f" %
             (100 * s["errors"]["sigma_v_rel_l2"], 100 * s["errors"]["sigma_h_rel_l2"],
              s["k_mid_depth"]))
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(d, "geostatic_stress.png"), dpi=120)
