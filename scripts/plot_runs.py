#!/usr/bin/python3
"""Several runs' history.csv side by side: one panel per column against time, one line per run,
over a window of time. For runs that share a start and part later (restarts with other keys).
usage: plot_runs.py OUT_PNG COLUMNS T0 T1 LABEL=RUN_DIR...
  COLUMNS: comma-separated history.csv columns; a column ending in ":log" gets a log axis
e.g. (docs/figures/results_wall_tear.png, with R=results/drag_wall_cohesion)
       plot_runs.py docs/figures/results_wall_tear.png particle_kinetic_energy:log,mean_distance \\
           0.62 0.70 "study run (cohesive wall)=results/study_base_variants/enabled-true__speedup-1.0" \\
           "no wall cohesion=$R/no_wall_cohesion" "½ DEM step=$R/branch_half_dem_step" \\
           "½ DEM step, no wall cohesion=$R/branch_half_dem_step_no_wall_cohesion" \\
           "½ DEM step, drag off=$R/branch_half_dem_step_no_drag" \\
           "½ DEM step, reaction lead 0.5=$R/branch_half_dem_step_reaction_lead" """
import sys

from plot_common import plt, read_csv

if len(sys.argv) < 6:
    sys.exit(__doc__)
out, columns, t0, t1 = sys.argv[1], sys.argv[2].split(","), float(sys.argv[3]), float(sys.argv[4])
runs = [a.split("=", 1) for a in sys.argv[5:]]
if any(len(r) != 2 for r in runs):
    sys.exit("give each run as LABEL=RUN_DIR")
histories = [(label, read_csv(f"{d}/history.csv")) for label, d in runs]
labels = {"particle_kinetic_energy": "particles' kinetic energy (J)",
          "mean_distance": "mean distance to the particles' centre (m)",
          "contacts": "contacts", "liquid_left": "liquid left",
          "max_overlap_over_r": "largest overlap / r"}
fig, axes = plt.subplots(len(columns), 1, figsize=(6.0, 2.4 * len(columns)), sharex=True,
                         squeeze=False)
for ax, spec in zip(axes[:, 0], columns):
    name, _, scale = spec.partition(":")
    for i, (label, h) in enumerate(histories):
        if name not in h:
            sys.exit(f"{label}: history.csv has no column {name}")
        pts = [(t, v) for t, v in zip(h["time"], h[name]) if t0 <= t <= t1]
        if not pts:
            sys.exit(f"{label}: history.csv has no row between t = {t0:g} and {t1:g} s")
        # Past the colour cycle's ten colours the lines tell apart by their style.
        ax.plot([p[0] for p in pts], [p[1] for p in pts], label=label, lw=1.2,
                ls=("-", "--", ":")[i // 10 % 3])
    if scale == "log":
        ax.set_yscale("log")
    ax.set_ylabel(labels.get(name, name))
axes[0, 0].legend(fontsize=7)
axes[-1, 0].set_xlabel("t (s)")
fig.tight_layout()
fig.savefig(out)
print(f"wrote {out}")
