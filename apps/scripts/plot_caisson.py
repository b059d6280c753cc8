"""Caisson sinking: sidewall effective earth pressure against depth at the report depths (the
paper's Figure 4), the EPWP field at each report depth (Figure 5), and the sinking resistance
against depth."""
import glob
import json
import os
import re

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
s = json.load(open(os.path.join(d, "summary.json")))


def tag_depth(path):
    m = re.search(r"_d([0-9.]+)m\.csv$", path)
    return float(m.group(1)) if m else 0.0


# Sidewall effective pressure on the outer face
files = sorted(glob.glob(os.path.join(d, "sidewall_pressure_d*m.csv")), key=tag_depth)
fig, ax = plt.subplots(figsize=(5.5, 6))
for f in files:
    c = read_csv(f)
    if not c:
        continue
    line, = ax.plot([p / 1e3 for p in c["effective_pressure"]], c["depth"], "o-",
                    label="SPH, blade at %g m" % tag_depth(f))
    ax.plot([p / 1e3 for p in c["k0_reference"]], c["depth"], ":", color=line.get_color(),
            label="K0 sigma'_v (at rest), %g m" % tag_depth(f))
ax.invert_yaxis()
ax.set_xlabel("sidewall effective earth pressure [kPa]")
ax.set_ylabel("depth below the soil surface [m]")
ax.set_title("Outer face (%s caisson)" % s.get("caisson_mode", ""))
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(d, "caisson_sidewall_pressure.png"), dpi=120)

# EPWP maps
maps = sorted(glob.glob(os.path.join(d, "pore_pressure_d*m.csv")), key=tag_depth)
if maps:
    fig, axes = plt.subplots(1, len(maps), figsize=(5 * len(maps), 4.5), squeeze=False)
    for ax, f in zip(axes[0], maps):
        c = read_csv(f)
        sc = ax.scatter(c["x"], c["y"], c=[e / 1e3 for e in c["epwp"]], s=6, cmap="viridis")
        ax.set_aspect("equal")
        ax.set_title("EPWP [kPa], blade at %g m" % tag_depth(f))
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        fig.colorbar(sc, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "caisson_epwp.png"), dpi=120)

# Resistance and EPWP under the blade against depth


def save_depth_plot(ax, fig, ylabel, name):
    ax.set_xlabel("blade depth [m]")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, name), dpi=120)


r = read_csv(os.path.join(d, "resistance.csv"))
if r:
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for key, label in [("outer_friction", "outer side friction"),
                       ("inner_friction", "inner side friction"),
                       ("blade_resistance", "blade resistance"),
                       ("total_resistance", "total")]:
        ax.plot(r["depth"], [v / 1e6 for v in r[key]], label=label)
    save_depth_plot(ax, fig, "sinking resistance [MN/m]", "caisson_resistance.png")
    if "epwp_blade" in r:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot(r["depth"], [v / 1e3 for v in r["epwp_blade"]], label="this run (box mean)")
        ax.axhspan(200, 240, color="tab:red", alpha=0.2, label="paper at 7 m: 200-240 kPa")
        ax.axhline(500, color="tab:red", ls="--", label="paper at 36 m: > 500 kPa")
        save_depth_plot(ax, fig, "EPWP under the blade [kPa]", "caisson_epwp_depth.png")
