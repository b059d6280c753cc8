"""Pressure of every particle against height, with the hydrostatic reference p = rho g (H - y)."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
prof = read_csv(os.path.join(d, "pressure_profile.csv"))
summary = json.load(open(os.path.join(d, "summary.json")))
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot([p / 1e3 for p in prof["p"]], prof["y"], ".", ms=2, label="SPH particles")
pairs = sorted(zip(prof["y"], prof["p_reference"]))
ax.plot([p / 1e3 for _, p in pairs], [y for y, _ in pairs], "k-", lw=1, label="rho g (H - y)")
ax.set_xlabel("pressure [kPa]")
ax.set_ylabel("y [m]")
ax.set_title("Hydrostatic column, rel. L2 error %.2f%%" %
             (100 * summary["errors"]["pressure_rel_l2"]))
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(d, "hydrostatic_pressure.png"), dpi=120)
