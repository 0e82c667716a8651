#!/usr/bin/python3
"""Two or more studies over the same axes side by side: the granule's packing density and the
drying time against one axis (log scale), one colour per value of another axis, one line style
per study (the first solid). Stalled runs are drawn open, torn-apart drops (results.csv's
torn_apart) crossed and off their line, runs not finished left out.
usage: plot_study_compare.py OUT_PNG X X_REF X_LABEL LINES LINES_REF LINES_LABEL LABEL=RESULTS_CSV...
e.g.   plot_study_compare.py docs/figures/results_drag_study.png fluid.surface_tension 0.00707 \\
           "σ/σ0" particles.cohesion_wet 150000 "ω_wet/ω_dry" \\
           "paper's settings=results/study_surface_tension/results.csv" \\
           "drag, water's viscosity=results/study_surface_tension_drag/results.csv" """
import sys

from plot_common import plt, read_csv, tick_label

out, x, xref, xlabel, lines, lref, llabel = sys.argv[1:8]
xref, lref = float(xref), float(lref)
studies = [a.split("=", 1) for a in sys.argv[8:]]
if len(studies) < 1 or any(len(s) != 2 for s in studies):
    sys.exit("give each study as LABEL=RESULTS_CSV")
studies = [(label, read_csv(path)) for label, path in studies]
styles = ["-", "--", ":", "-."]
figures = [("packing_density_hull", "packing density (hull)"), ("simulated_time", "dry at (s)")]

fig, axes = plt.subplots(1, 2, figsize=(8.2, 3.4))
values = sorted({float(v) for _, r in studies for v in r[lines]})
colours = {v: f"C{k}" for k, v in enumerate(values)}
for ax, (y, ylabel) in zip(axes, figures):
    for s, (label, r) in enumerate(studies):
        n = len(r["run"])
        torn = r.get("torn_apart", [0] * n)
        for lv in values:
            mine = [i for i in range(n) if float(r[lines][i]) == lv and r["status"][i] in ("done", "stalled")
                    and r.get(y, [""] * n)[i] != ""]
            whole = sorted((float(r[x][i]) / xref, float(r[y][i])) for i in mine if torn[i] != 1)
            if whole:
                ax.plot([p[0] for p in whole], [p[1] for p in whole], styles[s % len(styles)], marker="o",
                        color=colours[lv], markersize=4)
            for i in mine:
                if r["status"][i] == "stalled" and torn[i] != 1:
                    ax.plot(float(r[x][i]) / xref, float(r[y][i]), "o", color=colours[lv],
                            markerfacecolor="white", markersize=5, zorder=3)
                if torn[i] == 1:
                    ax.plot(float(r[x][i]) / xref, float(r[y][i]), "x", color=colours[lv], markersize=7, zorder=4)
    ax.set_xscale("log")
    xs = sorted({float(v) / xref for _, r in studies for v in r[x]})
    ax.set_xticks(xs)
    ax.set_xticklabels([tick_label(v) for v in xs])
    ax.minorticks_off()
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
for lv in values:
    axes[1].plot([], [], "o", color=colours[lv], label=f"{llabel} = {lv / lref:.3g}")
for s, (label, _) in enumerate(studies):
    axes[1].plot([], [], styles[s % len(styles)], color="0.3", label=label)
axes[1].plot([], [], "o", color="0.3", markerfacecolor="white", label="stalled, liquid left")
axes[1].plot([], [], "x", color="0.3", label="torn apart (off the line)")
axes[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
fig.tight_layout()
fig.savefig(out)
