#!/usr/bin/python3
"""Drying curve: liquid left (and the part of it on the box's walls) and the particles' mean
distance to the centre, and the granule's radius of gyration, versus time.
usage: plot_drying_curve.py HISTORY_CSV PNG"""
import math
import sys

from plot_common import plt, read_csv

h = read_csv(sys.argv[1])
t = [v * 1e3 for v in h["time"]]
# Before two particles touch there is no granule (its radius of gyration is 0): its columns
# are left out there, not drawn as a jump from zero.
size = h.get("granule_radius_of_gyration")
no_granule = [not (isinstance(v, float) and v > 0) for v in size] if size else []


def of_granule(column, scale):
    return [scale * v if isinstance(v, float) and not (no_granule and no_granule[i]) else math.nan
            for i, v in enumerate(h[column])]


fig, a = plt.subplots(figsize=(5, 3.8))
a.plot(t, [100 * v for v in h["liquid_left"]], "C0-", label="liquid left")
# Histories of earlier versions lack these columns, or hold nan where they were continued.
if "liquid_on_walls" in h:
    a.plot(t, [100 * v if isinstance(v, float) else math.nan for v in h["liquid_on_walls"]],
           "C0--", label="of it in the cells along the walls")
if "liquid_at_granule" in h:
    a.plot(t, of_granule("liquid_at_granule", 100), "C0:",
           label="of it within a cell of the granule")
a.set_xlabel("time (ms)")
a.set_ylabel("liquid left (%)", color="C0")
b = a.twinx()
b.plot(t, [v * 1e6 for v in h["mean_distance"]], "C1-",
       label="mean particle distance to their centre")
if "granule_radius_of_gyration" in h:
    b.plot(t, of_granule("granule_radius_of_gyration", 1e6), "C1:",
           label="granule's radius of gyration")
b.set_ylabel("distance to centre (µm)", color="C1")
b.set_ylim(bottom=0)
b.grid(False)
# Below the axes, where no curve runs.
fig.tight_layout(rect=(0, 0.14, 1, 1))
fig.legend(loc="lower center", ncol=2, fontsize=7, frameon=False)
fig.savefig(sys.argv[2])
