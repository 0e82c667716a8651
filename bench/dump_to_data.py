#!/usr/bin/env python3
"""Write the last snapshot of a LIGGGHTS 'dump custom ... id x y z radius' file as a LAMMPS data
file (id type diameter density x y z), so granula can start from the cluster LIGGGHTS packed.
usage: dump_to_data.py DUMP OUT [density=2000]"""
import sys

dump, out = sys.argv[1], sys.argv[2]
rho = float(sys.argv[3]) if len(sys.argv) > 3 else 2000.0
lines = open(dump).read().splitlines()
snap = None
i = 0
while i < len(lines):
    if lines[i].startswith('ITEM: TIMESTEP'):
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        j = i
        while not lines[j].startswith('ITEM: ATOMS'):
            j += 1
        cols = lines[j].split()[2:]
        snap = (step, cols, lines[j + 1:j + 1 + n])
        i = j + 1 + n
    else:
        i += 1
if snap is None:
    sys.exit(f"{dump}: no snapshot")
step, cols, rows = snap
ii, ix, iy, iz, ir = (cols.index(c) for c in ('id', 'x', 'y', 'z', 'radius'))
with open(out, 'w') as f:
    f.write(f"# {len(rows)} spheres: step {step} of {dump}\n\n{len(rows)} atoms\n1 atom types\n\n"
            "0 0.001 xlo xhi\n0 0.001 ylo yhi\n0 0.001 zlo zhi\n\nAtoms\n\n")
    for r in rows:
        v = r.split()
        f.write(f"{v[ii]} 1 {2 * float(v[ir]):.9e} {rho} {float(v[ix]):.12e} {float(v[iy]):.12e} "
                f"{float(v[iz]):.12e}\n")
print(f"wrote {out}: {len(rows)} particles from step {step}")
