#!/usr/bin/python3
"""DEM validation figure: (a) Verlet's second-order convergence of the Hertz contact time,
(b) restitution versus impact speed against the independent ODE integration.
usage: plot_dem_validation.py CONVERGENCE_CSV RESTITUTION_CSV PNG"""
import sys

from plot_common import plt, read_csv

conv, rest = read_csv(sys.argv[1]), read_csv(sys.argv[2])
fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.2))
n, e = conv["steps_per_contact"], conv["contact_time_error"]
a.loglog(n, e, "o-", label="|t_c / t_Hertz - 1|")
a.loglog(n, [e[0] * (n[0] / k) ** 2 for k in n], "k--", lw=0.8, label="slope -2")
a.set_xlabel("steps per contact")
a.set_ylabel("relative error")
a.set_title("(a) Hertz contact time, velocity Verlet")
a.legend()
b.semilogx(rest["impact_speed"], rest["reference"], "k-", label="1-D ODE (RK4)")
b.semilogx(rest["impact_speed"], rest["restitution"], "o", label="granula")
b.set_xlabel("impact speed (m/s)")
b.set_ylabel("coefficient of restitution")
b.set_title("(b) damping gamma = 0.2 Pa s")
b.legend()
fig.tight_layout()
fig.savefig(sys.argv[3])
