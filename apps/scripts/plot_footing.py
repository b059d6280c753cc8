"""Load-settlement curve of the strip footing, q/c against settlement, with Prandtl's N_c."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
ls = read_csv(os.path.join(d, "load_settlement.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
fig, ax = plt.subplots(figsize=(6, 4.5))
ax.plot(ls["settlement"], ls["q_over_c"], "-", label="SPH")
ax.axhline(s["N_c_reference"], color="k", ls="--", label="Prandtl N_c = 2 + pi")
ax.set_xlabel("settlement [m]")
ax.set_ylabel("q / c")
ax.set_title("Strip footing: q_u / c = %.3f (error %.1f%%)" %
             (s["q_u_over_c"], 100 * s["errors"]["bearing_capacity_rel"]))
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(d, "footing_load_settlement.png"), dpi=120)
