"""Caisson sinking: sidewall effective earth pressure against depth at the report depths (the
paper's Figure 4), the EPWP field at each report depth (Figure 5), and the sinking resistance
against depth."""
import glob
import json
import math
import os
import re

from plot_common import matplotlib_pyplot, out_dir, read_csv

d = out_dir()
plt = matplotlib_pyplot()
s = json.load(open(os.path.join(d, "summary.json")))


def tag_depth(path):
    m = re.search(r"_d([0-9.]+)m\.csv$", path)
    return float(m.group(1)) if m else 0.0


def remove_stale(name):
    """A plot this run has no data for: remove the one an earlier run may have left."""
    path = os.path.join(d, name)
    if os.path.exists(path):
        os.remove(path)


def active_over_k0(prm):
    """K_a / K0 of the run's soil (K_a = tan^2(45 - phi/2), K0 as Soil/earth_pressure gives it:
    jaky 1 - sin phi, value Soil/k0), from parameters.prm; None if it cannot be read."""
    try:
        text = open(prm).read()
    except OSError:
        return None
    def value(key):
        m = re.search(r"^\s*set\s+%s\s*=\s*(\S+)" % key, text, re.M)
        return m.group(1) if m else None
    try:
        phi = math.radians(float(value("friction_angle")))
        k0 = 1.0 - math.sin(phi) if value("earth_pressure") == "jaky" else float(value("k0"))
    except (TypeError, ValueError):
        return None
    return math.tan(math.pi / 4 - phi / 2) ** 2 / k0 if k0 > 0 else None


# Sidewall effective pressure on the outer face: one SPH profile per report depth that has
# one (a report above the first bin centre, dx/2, has none), and one K0 line (the reference
# depends on the depth only, so the reports' K0 lines coincide: the deepest covers them all).
files = sorted(glob.glob(os.path.join(d, "sidewall_pressure_d*m.csv")), key=tag_depth)
profiles = [(tag_depth(f), c) for f, c in ((f, read_csv(f)) for f in files) if c and c["depth"]]
if profiles:
    fig, ax = plt.subplots(figsize=(5.5, 6))
    for k, (depth, c) in enumerate(profiles):
        colour = "C%d" % k
        ax.plot([p / 1e3 for p in c["effective_pressure"]], c["depth"], "o-", color=colour,
                alpha=0.5, label="contact reactions, blade at %g m" % depth)
        if "stress_pressure" in c:
            ax.plot([p / 1e3 for p in c["stress_pressure"]], c["depth"], "s-", color=colour,
                    label="soil stress 3 dx out, blade at %g m" % depth)
    deepest = max(profiles, key=lambda dc: max(dc[1]["depth"]))[1]
    # from the surface, where sigma'_v = 0, so that a one-bin profile still shows the line
    ax.plot([0.0] + [p / 1e3 for p in deepest["k0_reference"]], [0.0] + deepest["depth"], ":",
            color="k", label="K0 sigma'_v (at rest)")
    # Rankine's K_a sigma'_v (smooth wall) beside it, from the run's Soil parameters
    k_ratio = active_over_k0(os.path.join(d, "parameters.prm"))
    if k_ratio:
        ax.plot([0.0] + [k_ratio * p / 1e3 for p in deepest["k0_reference"]],
                [0.0] + deepest["depth"], "--", color="k", lw=0.8,
                label="K_a sigma'_v (Rankine, active)")
    ax.invert_yaxis()
    ax.set_xlabel("sidewall effective earth pressure [kPa]")
    ax.set_ylabel("depth below the soil surface [m]")
    ax.set_title("Outer face (%s caisson)" % s.get("caisson_mode", ""))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "caisson_sidewall_pressure.png"), dpi=120)
else:
    print("plot_caisson: no report has a sidewall pressure profile (the blade did not pass "
          "dx/2 below the surface before a report); no caisson_sidewall_pressure.png")
    remove_stale("caisson_sidewall_pressure.png")


def draw_caisson(ax, outline):
    """The caisson wall: its outline (closed by the top) filled grey."""
    if outline and outline["x"]:
        ax.fill(outline["x"], outline["y"], facecolor="0.6", edgecolor="k", lw=0.8, zorder=3)


# EPWP maps: one colour scale for every panel, symmetric about 0 and clipped at the larger
# magnitude of the 1st and 99th percentiles of all panels' values (a few particles at the blade
# tip would otherwise set the scale); top row the whole block, bottom row zoomed on the blade.
maps = sorted(glob.glob(os.path.join(d, "pore_pressure_d*m.csv")), key=tag_depth)
panels = []
for f in maps:
    c = read_csv(f)
    if not c:
        continue
    o = os.path.join(d, "caisson_outline_d%gm.csv" % tag_depth(f))
    panels.append((tag_depth(f), c, read_csv(o) if os.path.exists(o) else None))
if panels:
    import numpy as np
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    values = np.concatenate([np.asarray(c["epwp"], dtype=float) / 1e3 for _, c, _ in panels])
    values = values[np.isfinite(values)]
    low, high = np.percentile(values, [1, 99]) if values.size else (0.0, 0.0)
    limit = max(abs(low), abs(high)) or 1.0
    norm = Normalize(vmin=-limit, vmax=limit)
    cmap = plt.get_cmap("RdBu_r")
    n = len(panels)
    fig, axes = plt.subplots(2, n, figsize=(4.8 * n + 1.2, 9), squeeze=False,
                             constrained_layout=True)
    for k, (depth, c, outline) in enumerate(panels):
        for row, ax in enumerate(axes[:, k]):
            ax.scatter(c["x"], c["y"], c=[e / 1e3 for e in c["epwp"]], s=5 if row == 0 else 24,
                       cmap=cmap, norm=norm, linewidths=0)
            draw_caisson(ax, outline)
            ax.set_aspect("equal")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            if row == 0:
                ax.set_title("EPWP, blade at %g m" % depth)
            elif outline and outline["x"]:
                # a square window of 6 wall thicknesses round the blade tip (the lowest vertex)
                tip = min(range(len(outline["y"])), key=lambda i: outline["y"][i])
                width = max(outline["x"]) - min(outline["x"])
                half = 3 * max(width, 1.0)
                xc = 0.5 * (max(outline["x"]) + min(outline["x"]))
                yc = outline["y"][tip]
                ax.set_xlim(xc - half, xc + half)
                ax.set_ylim(yc - half, yc + half)
                ax.set_title("zoom on the blade")
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes.ravel().tolist(), extend="both",
                 shrink=0.8, label="excess pore-water pressure [kPa]\n(scale clipped at \u00b1%.3g "
                                   "kPa: 1st-99th percentile)" % limit)
    fig.savefig(os.path.join(d, "caisson_epwp.png"), dpi=120)
else:
    remove_stale("caisson_epwp.png")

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

# Self-weight sinking (Structure/Motion/mode = free): blade depth and inner soil depth against
# time, and the sinking coefficient K_st = (G - F_w) / (R_f + R_b) of each time-series row
# against the blade depth, with the stagnation and sudden-sinking events.
ts_path = os.path.join(d, "timeseries.csv")
ts = read_csv(ts_path) if os.path.exists(ts_path) else {}
if s.get("self_weight", {}).get("mode") == "free" and ts and "sinking_coefficient" in ts:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    ax1.plot(ts["time"], ts["depth"], label="blade depth")
    ax1.plot(ts["time"], ts["inner_soil_depth"], "--", label="inner soil level (scheduled)")
    events = s.get("events", {})
    for k, e in enumerate(events.get("stagnation", [])):
        ax1.axvspan(e["time"], e["end_time"] if e["end_time"] is not None else ts["time"][-1],
                    color="tab:red", alpha=0.15, label="stagnation" if k == 0 else None)
    for k, e in enumerate(events.get("sudden_sinking", [])):
        ax1.axvline(e["time"], color="tab:purple", ls=":",
                    label="sudden sinking" if k == 0 else None)
    ax1.invert_yaxis()
    ax1.set_xlabel("time [s]")
    ax1.set_ylabel("depth below the soil surface [m]")
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=8)
    pairs = [(dep, k) for dep, k in zip(ts["depth"], ts["sinking_coefficient"])
             if isinstance(k, float) and k == k and 0 < k < 3]
    if pairs:
        ax2.plot([k for _, k in pairs], [dep for dep, _ in pairs], ".", ms=3,
                 label="K_st of each time-series row")
    ax2.axvspan(1.05, 1.25, color="tab:green", alpha=0.15, label="design range 1.05-1.25")
    ax2.axvline(1.0, color="k", lw=0.8)
    ax2.invert_yaxis()
    ax2.set_xlabel("sinking coefficient K_st = (G - F_w) / (R_f + R_b)")
    ax2.set_ylabel("blade depth [m]")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=8)
    fig.suptitle("Self-weight sinking: G = %.2f MN/m" % (s["self_weight"]["weight"] / 1e6))
    fig.tight_layout()
    fig.savefig(os.path.join(d, "caisson_sinking.png"), dpi=120)
else:
    remove_stale("caisson_sinking.png")
