#!/usr/bin/python3
"""Figures of a parameter study: a granule figure versus one axis (log scale), one line per
value of another axis (the paper's figure 7), and a montage of the runs' cross-sections, rows
the line axis, columns the x axis (the paper's figure 6).
usage: plot_study.py RESULTS_CSV STUDY_DIR X X_REF X_LABEL LINES LINES_REF LINES_LABEL Y"""
import os
import sys

from plot_common import plt, read_csv, tick_label

csv, study, x, xref, xlabel, lines, lref, llabel, y = sys.argv[1:10]
xref, lref = float(xref), float(lref)
r = read_csv(csv)
# A stalled drying run is a granule too (its drying stopped with liquid left): drawn open.
done = [i for i, s in enumerate(r["status"]) if s in ("done", "stalled") and r.get(y, [""] * 999)[i] != ""]
stalled = {i for i in done if r["status"][i] == "stalled"}
# A drop torn apart (the sweep's torn_apart: its largest cluster holds under half of the
# particles) is no granule of it.
broken = {i for i in done if r.get("torn_apart", [0] * len(r["run"]))[i] == 1}
def share(i):
    return float(r["granule_share"][i])
xs = sorted({float(r[x][i]) for i in range(len(r["run"]))})
ls = sorted({float(r[lines][i]) for i in range(len(r["run"]))}) if lines else [None]

fig, ax = plt.subplots(figsize=(4.5, 3.4))
for lv in ls:
    # A torn-apart drop's point is drawn crossed, off its line: its figure is no granule's.
    pts = sorted((float(r[x][i]) / xref, float(r[y][i])) for i in done
                 if (lv is None or float(r[lines][i]) == lv) and i not in broken)
    if pts:
        label = None if lv is None else f"{llabel} = {lv / lref:.3g}"
        line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
        open_pts = [(float(r[x][i]) / xref, float(r[y][i])) for i in stalled if lv is None or float(r[lines][i]) == lv]
        if open_pts:
            ax.plot([p[0] for p in open_pts], [p[1] for p in open_pts], "o", color=line.get_color(),
                    markerfacecolor="white", zorder=3)
    else:
        line = None
    crossed = [(float(r[x][i]) / xref, float(r[y][i])) for i in broken if lv is None or float(r[lines][i]) == lv]
    if crossed:
        ax.plot([p[0] for p in crossed], [p[1] for p in crossed], "x",
                color=line.get_color() if line else "black", markersize=8, zorder=4)
if stalled:
    ax.plot([], [], "o", color="0.3", markerfacecolor="white", label="stalled, liquid left")
if broken:
    ax.plot([], [], "x", color="0.3", label="granule under half the particles (off the line)")
ax.set_xscale("log")
# Ticks at the study's own values (1/10, 1/3, 1, ... of the reference), not at powers of ten.
ax.set_xticks([v / xref for v in xs])
ax.set_xticklabels([tick_label(v / xref) for v in xs])
ax.minorticks_off()
ax.set_xlim(min(xs) / xref / 1.4, max(xs) / xref * 1.4)
ax.set_xlabel(xlabel)
# The granule's figures by what they measure (granule.json's names otherwise).
names = {"packing_density_hull": "packing density (convex hull)",
         "packing_density_equivalent_sphere": "packing density (equivalent sphere)",
         "radius_of_gyration": "radius of gyration (m)", "outer_radius": "outer radius (m)",
         "mean_coordination": "mean coordination number"}
ax.set_ylabel(names.get(y, y.replace("_", " ")))
if lines or stalled or broken:
    # Beside the axes, where it hides no point.
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    fig.set_size_inches(7.0, 3.4)
fig.tight_layout()
fig.savefig(os.path.join(study, "packing_density.png"))

# Montage of the cross-sections, drawn from each run's cross_section.csv on one common scale.
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

fig, axes = plt.subplots(len(ls), len(xs), figsize=(1.7 * len(xs) + 0.6, 1.7 * len(ls) + 0.5), squeeze=False)
lim = 50.0
sections = {}
for i in range(len(r["run"])):
    f = os.path.join(study, r["run"][i], "cross_section.csv")
    if os.path.exists(f):
        sections[i] = read_csv(f)
        lim = max([lim] + [abs(v) * 1e6 + 15 for v in sections[i].get("x", []) + sections[i].get("y", [])])
for a in axes.flat:
    a.set_xticks([])
    a.set_yticks([])
    a.set_aspect("equal")
    a.grid(False)
for i in range(len(r["run"])):
    col = xs.index(float(r[x][i]))
    row = ls.index(float(r[lines][i])) if lines else 0
    a = axes[row][col]
    a.set_xlim(-lim, lim)
    a.set_ylim(-lim, lim)
    if i in sections:
        c = sections[i]
        a.add_collection(PatchCollection([Circle((px * 1e6, py * 1e6), pr * 1e6) for px, py, pr in
                                          zip(c.get("x", []), c.get("y", []), c.get("radius", []))],
                                         facecolor="0.35", edgecolor="k", linewidth=0.1))
        if i in done:
            note = (" stalled" if i in stalled else "") + \
                (f", {100 * share(i):.2g} % of the particles" if i in broken else "")
            a.text(0.03, 0.03, f"{float(r[y][i]):.3f}" + note, fontsize=6, transform=a.transAxes)
    else:
        a.text(0.5, 0.5, "missing", ha="center", va="center", fontsize=7, transform=a.transAxes)
    if row == 0:
        a.set_title(f"{xlabel} = {float(r[x][i]) / xref:.3g}", fontsize=7)
    if col == 0 and lines:
        a.set_ylabel(f"{llabel} = {float(r[lines][i]) / lref:.3g}", fontsize=7)
fig.suptitle(f"cross-sections (slab of two diameters through the centre of mass); number: {names.get(y, y.replace('_', ' '))}",
             fontsize=7)
fig.tight_layout()
fig.savefig(os.path.join(study, "cross_sections.png"))
