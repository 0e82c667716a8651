"""Paper fig. 3: (a) passage work versus contact angle, (b) final speed versus contact angle.

usage: plot_capillary_energy.py capillary_energy.csv out.png radius density sigma
"""
import math
import sys

from plot_common import plt, read_csv

csv_path, png, r, rho, sigma = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:6])
d = read_csv(csv_path)
mass = rho * 4.0 / 3.0 * math.pi * r**3
unit = math.pi * sigma * r * r  # work in units of pi sigma r^2

thetas = [t * 0.5 for t in range(361)]
exact = [8.0 / 3.0 * math.cos(math.radians(t)) for t in thetas]
printed = [0.75 * math.pi * math.cos(math.radians(t)) for t in thetas]

fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
a.plot(thetas, exact, "k-", label="exact integral of eq. 18: (8/3) cos Θ")
a.plot(thetas, printed, "r--", label="paper's printed eq. 20: (3/4) π cos Θ")
styles = {"analytic": ("o", "C0", 6), "plic": ("+", "C2", 9), "alpha_gradient": ("s", "C1", 4),
          "alpha_gradient_raw": ("x", "C3", 4)}
shown = set()
for i, label in enumerate(d["surface_mode"]):
    if d["outcome"][i] != "passed":
        continue
    mode = label.split("/")[0]
    m, c, s = styles[mode]
    w = 0.5 * mass * (d["v_final"][i] ** 2 - d["v0"][i] ** 2) / unit
    a.plot(d["theta_deg"][i], w, m, color=c, ms=s, mfc="none" if mode == "alpha_gradient" else c,
           alpha=0.6 if mode == "alpha_gradient" else 1.0,
           label=None if mode in shown else
           f"runs, {mode.replace('_raw', ' (raw field)').replace('_', '-')}")
    shown.add(mode)
a.set_xlabel("contact angle Θ (deg)")
a.set_ylabel("passage work W / (π σ r²)")
a.set_title("(a) work of a full passage, gas to liquid")
a.set_xticks(range(0, 181, 30))
a.legend(fontsize=7)

for k, v0 in enumerate(sorted(set(d["v0"]))):
    c = f"C{k}"
    line = []
    for t in thetas:
        v2 = v0 * v0 + 2.0 * 8.0 / 3.0 * unit * math.cos(math.radians(t)) / mass
        line.append(math.sqrt(v2) if v2 > 0 else v0)
    b.plot(thetas, line, "-", color=c, lw=1, label=f"v0 = {v0:g} m/s")
    for i, label in enumerate(d["surface_mode"]):
        if d["v0"][i] != v0:
            continue
        mode = label.split("/")[0]
        m, _, s = styles[mode]
        b.plot(d["theta_deg"][i], d["v_final"][i], m, color=c, ms=s,
               mfc="none" if mode == "alpha_gradient" else c,
               alpha=0.5 if mode == "alpha_gradient" else 1.0)
b.plot([], [], "ko", label="analytic")
b.plot([], [], "k+", ms=9, label="plic")
b.plot([], [], "ks", mfc="none", ms=4, label="alpha-gradient")
if "alpha_gradient_raw" in shown:
    b.plot([], [], "kx", ms=4, label="alpha-gradient (raw field)")
b.set_xlabel("contact angle Θ (deg)")
b.set_ylabel("final speed (m/s)")
b.set_title("(b) speed after the passage (lines: exact)")
b.set_xticks(range(0, 181, 30))
b.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(png)
