"""Terzaghi isochrones u/u0 against z/H (SPH rows against the series) and the degree of
consolidation U(T_v)."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
iso = read_csv(os.path.join(d, "isochrones.csv"))
ts = read_csv(os.path.join(d, "timeseries.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.5))
targets = sorted(set(iso["T_v_target"]))
for k, t in enumerate(targets):
    idx = [i for i, v in enumerate(iso["T_v_target"]) if v == t]
    z = [iso["z_over_H"][i] for i in idx]
    a1.plot([iso["u_over_u0_reference"][i] for i in idx], z, "-", color="C%d" % k,
            label="T_v = %g" % t)
    a1.plot([iso["u_over_u0"][i] for i in idx], z, "o", ms=3, color="C%d" % k)
a1.invert_yaxis()
a1.set_xlabel("u / u0")
a1.set_ylabel("z / H (from the drained top)")
a1.set_title("isochrones: series (lines), SPH (dots)")
a1.legend(fontsize=8)
a2.semilogx([t for t in ts["T_v"] if t > 0], [u for t, u in zip(ts["T_v"], ts["U"]) if t > 0],
            "-", label="SPH")
a2.semilogx([t for t in ts["T_v"] if t > 0],
            [u for t, u in zip(ts["T_v"], ts["U_reference"]) if t > 0], "k--", label="Terzaghi")
a2.set_xlabel("T_v")
a2.set_ylabel("U")
a2.set_title("degree of consolidation, L2 error %.3f" % s["errors"]["U_l2"])
a2.legend()
a2.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(os.path.join(d, "consolidation.png"), dpi=120)
