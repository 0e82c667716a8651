#!/usr/bin/python3
"""Cross-sections of several runs side by side, on one scale, each titled and marked with its
packing density (granule.json). For comparing runs that are not a grid.
usage: plot_cross_sections.py OUT_PNG RUN_DIR:TITLE [RUN_DIR:TITLE ...]"""
import json
import os
import sys

from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle
from plot_common import plt, read_csv

out = sys.argv[1]
runs = [a.split(":", 1) for a in sys.argv[2:]]
fig, axes = plt.subplots(1, len(runs), figsize=(max(2.2 * len(runs) + 0.3, 5.0), 2.6), squeeze=False)
sections = [read_csv(os.path.join(d, "cross_section.csv")) for d, _ in runs]
lim = max([50.0] + [abs(v) * 1e6 + 15 for c in sections for v in c.get("x", []) + c.get("y", [])])
for a, (d, title), c in zip(axes[0], runs, sections):
    a.set_xlim(-lim, lim)
    a.set_ylim(-lim, lim)
    a.set_aspect("equal")
    a.grid(False)
    a.set_xticks([])
    a.set_yticks([])
    a.add_collection(PatchCollection([Circle((x * 1e6, y * 1e6), r * 1e6) for x, y, r in
                                      zip(c.get("x", []), c.get("y", []), c.get("radius", []))],
                                     facecolor="0.35", edgecolor="k", linewidth=0.1))
    with open(os.path.join(d, "granule.json")) as f:
        g = json.load(f)
    a.set_title(title, fontsize=7)
    a.text(0.03, 0.03, f"{g['packing_density_hull']:.3f}", fontsize=7, transform=a.transAxes)
axes[0][0].set_ylabel(f"frame {2 * lim:.0f} µm wide", fontsize=7)
fig.suptitle("slabs of two diameters through the centre of mass; number: packing density (hull)",
             fontsize=7)
fig.tight_layout()
fig.savefig(out, dpi=150)
