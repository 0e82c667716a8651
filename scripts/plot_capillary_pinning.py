"""Paper fig. 5: h/r over time, one panel per viscosity, one line per contact angle.

usage: plot_capillary_pinning.py capillary_pinning_traj.csv capillary_pinning.csv out.png
"""
import math
import sys

from plot_common import plt, read_csv

traj, result, png = sys.argv[1:4]
d = read_csv(traj)
res = read_csv(result)
etas = sorted(set(d["viscosity"]))
thetas = sorted(set(d["theta_deg"]))
# The field modes for comparison: one aligned and the tilted interface of the paper's estimator.
dotted = "alpha_gradient/tilted30"

fig, axes = plt.subplots(1, len(etas), figsize=(4 * len(etas), 4), sharey=True)
axes = axes if len(etas) > 1 else [axes]
cmap = plt.get_cmap("viridis")
for ax, eta in zip(axes, etas):
    for k, th in enumerate(thetas):
        c = cmap(k / max(len(thetas) - 1, 1))
        for mode, style, lw in (("analytic", "-", 1.4), (dotted, ":", 1.0)):
            t = [d["t"][i] * 1e6 for i in range(len(d["t"]))
                 if d["surface_mode"][i] == mode and d["viscosity"][i] == eta
                 and d["theta_deg"][i] == th]
            h = [d["h_over_r"][i] for i in range(len(d["t"]))
                 if d["surface_mode"][i] == mode and d["viscosity"][i] == eta
                 and d["theta_deg"][i] == th]
            if t:
                ax.plot(t, h, style, color=c, lw=lw,
                        label=f"Θ = {th:g}°" if mode == "analytic" else None)
                ejected = any(res["surface_mode"][i] == mode and res["viscosity"][i] == eta
                              and res["theta_deg"][i] == th and res["outcome"][i] == "ejected"
                              for i in range(len(res["outcome"])))
                if ejected:
                    ax.plot(t[-1], h[-1], "x", color=c, ms=6)
        ax.axhline(math.cos(math.radians(th)), color=c, ls="--", lw=0.7)
    ax.set_title(f"η = {eta * 1e3:g} mPa·s")
    ax.set_xlabel("t (µs)")
    ax.set_ylim(-1.15, 1.15)
axes[0].set_ylabel("h / r")
axes[0].plot([], [], "k-", label="analytic")
axes[0].plot([], [], "k:", label="alpha-gradient, 30° tilt")
axes[0].plot([], [], "k--", lw=0.7, label="h_eq = r cos Θ")
axes[0].plot([], [], "kx", label="ejected")
handles, labels = axes[0].get_legend_handles_labels()
fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=7, frameon=False)
fig.tight_layout(rect=(0, 0.07, 1, 1))
fig.savefig(png)
