#!/usr/bin/python3
"""Drying curve: liquid left (and the part of it on the box's walls) and the particles' mean
distance to the centre, and the granule's radius of gyration, versus time.
usage: plot_drying_curve.py HISTORY_CSV PNG"""
import math
import sys

from plot_common import plt, read_csv

h = read_csv(sys.argv[1])
t = [v * 1e3 for v in h["time"]]
fig, a = plt.subplots(figsize=(5, 3.2))
a.plot(t, [100 * v for v in h["liquid_left"]], "C0-", label="liquid left")
# Histories of earlier versions lack these columns, or hold nan where they were continued.
if "liquid_on_walls" in h:
    a.plot(t, [100 * v if isinstance(v, float) else math.nan for v in h["liquid_on_walls"]],
           "C0--", label="of it in the cells along the walls")
if "liquid_at_granule" in h:
    a.plot(t, [100 * v if isinstance(v, float) else math.nan for v in h["liquid_at_granule"]],
           "C0:", label="of it within a cell of the granule")
a.set_xlabel("time (ms)")
a.set_ylabel("liquid left (%)", color="C0")
b = a.twinx()
b.plot(t, [v * 1e6 for v in h["mean_distance"]], "C1-",
       label="mean particle distance to their centre")
if "granule_radius_of_gyration" in h:
    b.plot(t, [v * 1e6 if isinstance(v, float) else math.nan
               for v in h["granule_radius_of_gyration"]], "C1:",
           label="granule's radius of gyration")
b.set_ylabel("distance to centre (µm)", color="C1")
b.grid(False)
fig.legend(loc="upper right", bbox_to_anchor=(0.86, 0.95), fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2])
