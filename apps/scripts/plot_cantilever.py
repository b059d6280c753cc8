"""Cantilever convergence: relative tip-deflection error against degrees of freedom and against
wall time, log-log (convergence.csv of a cantilever run)."""
import json
import os

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
c = read_csv(os.path.join(d, "convergence.csv"))
s = json.load(open(os.path.join(d, "summary.json")))
# Errors at round-off (Q3 reproduces the cubic exact field) would be 0 on a log axis.
err = [max(e, 1e-16) for e in c["error"]]
label = "Q%d" % s.get("fe_degree", 2)

fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
for ax, key, xlabel in ((axes[0], "dofs", "degrees of freedom"),
                        (axes[1], "wall_seconds", "wall time [s]")):
    x = c[key]
    ax.loglog(x, err, "o-", label=label)
    for xi, ei, m in zip(x, err, c["mesh"]):
        ax.annotate(str(m), (xi, ei), textcoords="offset points", xytext=(5, 4), fontsize=8)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("relative tip deflection error")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
orders = [o for o in c.get("order", []) if isinstance(o, float)]
fig.suptitle("Timoshenko-Goodier cantilever, %s: error %.2e on %s%s" %
             (label, s["errors"]["tip_deflection_rel"], s.get("error_mesh", "?").split(" ")[0],
              (", observed order in h %.2f" % orders[-1]) if orders else ""))
fig.tight_layout()
fig.savefig(os.path.join(d, "cantilever_convergence.png"), dpi=120)
