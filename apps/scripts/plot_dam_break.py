"""Surge front Z = x/a against T = t sqrt(2g/a), SPH against Martin & Moyce (1952) Table 2."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
ts = read_csv(os.path.join(d, "timeseries.csv"))
cmp_ = read_csv(os.path.join(d, "front_comparison.csv"))
summary = json.load(open(os.path.join(d, "summary.json")))
fig, ax = plt.subplots(figsize=(6, 4.5))
ax.plot(ts["T"], ts["Z"], "-", label="SPH surge front")
ax.plot(cmp_["T"], cmp_["Z_reference"], "ko", mfc="none", label="Martin & Moyce (1952)")
ax.set_xlabel("T = t sqrt(2g/a)")
ax.set_ylabel("Z = x/a")
ax.set_title("Dam break, front rel. L2 error %.2f%%" % (100 * summary["errors"]["front_rel_l2"]))
ax.grid(alpha=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(d, "dam_break_front.png"), dpi=120)
