#!/usr/bin/python3
"""Cross-section of a granule: particles of a slab through the centre of mass, drawn as discs
(the paper's figure 6). usage: plot_cross_section.py CSV PNG [TITLE]"""
import sys

from plot_common import plt, read_csv
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

c = read_csv(sys.argv[1])
fig, ax = plt.subplots(figsize=(4.6, 4))
um = 1e6
discs = [Circle((x * um, y * um), r * um) for x, y, r in zip(c.get("x", []), c.get("y", []), c.get("radius", []))]
coll = PatchCollection(discs, cmap="viridis", edgecolor="k", linewidth=0.2)
coll.set_array([z * um for z in c.get("z", [])])
ax.add_collection(coll)
lim = max([abs(v) * um + 20 for v in c.get("x", []) + c.get("y", [])] + [50])
ax.set_xlim(-lim, lim)
ax.set_ylim(-lim, lim)
ax.set_aspect("equal")
ax.set_xlabel("x (µm)")
ax.set_ylabel("y (µm)")
ax.grid(False)
fig.colorbar(coll, ax=ax, shrink=0.8, label="z (µm) in the slab")
if len(sys.argv) > 3:
    ax.set_title(sys.argv[3], fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2])
