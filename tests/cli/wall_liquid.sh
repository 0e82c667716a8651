#!/usr/bin/env bash
# The liquid on the box's walls: a tiny drop placed against the x- wall leaves liquid in the
# cells along it. The history's liquid_on_walls is the part of liquid_left in those cells;
# granule.json carries it, and `granula analyze` measures it again from the fluid snapshot
# where the history has no such column (a run of an earlier version).
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
c="$src/tests/cases/tiny_drop.toml"
"$granula" run "$c" -o "$out/r" --threads 2 --set drop.centre=[40e-6,80e-6,80e-6] \
  --set simulation.end_time=1e-3 > "$out/log.txt"
head -1 "$out/r/history.csv" | grep -q ",granule_radius_of_gyration,liquid_on_walls,liquid_at_granule$"
# On the walls from the first row (the drop reaches into the wall cells), never more than all.
python3 - "$out/r/history.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
first, last = rows[0], rows[-1]
for r in rows:
    w, l = float(r["liquid_on_walls"]), float(r["liquid_left"])
    assert 0 < w <= l * (1 + 1e-9), (r["time"], w, l)
# At the start, the cap of the drop (R = 40 um, touching the x- side) within the wall cells'
# layer, h = dx = 160/12 um: h^2 (3R - h) / (4 R^3) = 0.0740 of its volume.
R, h = 40e-6, 160e-6 / 12
cap = h * h * (3 * R - h) / (4 * R**3)
w0 = float(first["liquid_on_walls"]) / float(first["liquid_left"])
assert abs(w0 / cap - 1) < 0.03, (w0, cap)
PY
run_value=$(sed -n 's/^  "liquid_on_walls": \(.*\),$/\1/p' "$out/r/granule.json")
column() { python3 -c "import csv, sys; print(list(csv.DictReader(open(sys.argv[1])))[-1][sys.argv[2]])" "$@"; }
hist_value=$(column "$out/r/history.csv" liquid_on_walls)
python3 -c "import sys; a, b = float('$run_value'), float('$hist_value'); sys.exit(abs(a - b) > 1e-5 * b)" ||
  { echo "granule.json $run_value, history $hist_value"; exit 1; }
# A history without the column: analyze takes it from the fluid snapshot of the same time.
cut -d, -f1-26 "$out/r/history.csv" > "$out/h.csv" && mv "$out/h.csv" "$out/r/history.csv"
sed -i '/"liquid_on_walls"/d' "$out/r/granule.json"
"$granula" analyze "$out/r" > /dev/null 2>&1
from_vti=$(sed -n 's/^  "liquid_on_walls": \(.*\),$/\1/p' "$out/r/granule.json")
python3 -c "import sys; a, b = float('$from_vti'), float('$hist_value'); sys.exit(abs(a - b) > 1e-5 * b)" ||
  { echo "from the fluid snapshot $from_vti, history $hist_value"; exit 1; }
# A box of 12 x 15 x 18 cells, periodic along x, the drop against its x- and z- sides: only
# the z- side is a wall. analyze reads the snapshot in the writer's axis order and takes the
# periodic sides from case.toml: a wrong order, or x taken for a wall, changes the sum.
"$granula" run "$c" -o "$out/p" --threads 2 --set 'domain.max=[160e-6,200e-6,240e-6]' \
  --set boundary.x_low=periodic --set boundary.x_high=periodic \
  --set 'drop.centre=[40e-6,100e-6,40e-6]' --set simulation.end_time=5e-4 > /dev/null
grep -q 'WholeExtent="0 12 0 15 0 18"' "$out/p/vtk/fluid_00000.vti"
hist_value=$(column "$out/p/history.csv" liquid_on_walls)
python3 -c "import sys; sys.exit(not float('$hist_value') > 0.01)" || { echo "on the z- wall: $hist_value"; exit 1; }
cut -d, -f1-26 "$out/p/history.csv" > "$out/h.csv" && mv "$out/h.csv" "$out/p/history.csv"
sed -i '/"liquid_on_walls"/d' "$out/p/granule.json"
"$granula" analyze "$out/p" > /dev/null 2>&1
from_vti=$(sed -n 's/^  "liquid_on_walls": \(.*\),$/\1/p' "$out/p/granule.json")
python3 -c "import sys; a, b = float('$from_vti'), float('$hist_value'); sys.exit(abs(a - b) > 1e-5 * b)" ||
  { echo "periodic x: from the fluid snapshot $from_vti, history $hist_value"; exit 1; }
# A drop clear of the walls has none.
"$granula" run "$c" -o "$out/clear" --threads 2 --set simulation.end_time=2e-4 > /dev/null
grep -q '"liquid_on_walls": 0,' "$out/clear/granule.json" || { cat "$out/clear/granule.json"; exit 1; }
echo "wall liquid ok"
