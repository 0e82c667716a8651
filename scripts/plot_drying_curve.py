#!/usr/bin/python3
"""Drying curve: liquid left and the particles' mean distance to the centre versus time.
usage: plot_drying_curve.py HISTORY_CSV PNG"""
import sys

from plot_common import plt, read_csv

h = read_csv(sys.argv[1])
t = [v * 1e3 for v in h["time"]]
fig, a = plt.subplots(figsize=(5, 3.2))
a.plot(t, [100 * v for v in h["liquid_left"]], "C0-", label="liquid left")
a.set_xlabel("time (ms)")
a.set_ylabel("liquid left (%)", color="C0")
b = a.twinx()
b.plot(t, [v * 1e6 for v in h["mean_distance"]], "C1-",
       label="mean particle distance to their centre")
b.set_ylabel("mean distance to centre (µm)", color="C1")
b.grid(False)
fig.legend(loc="upper right", bbox_to_anchor=(0.86, 0.95), fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2])
