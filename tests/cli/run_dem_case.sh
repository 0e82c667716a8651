#!/usr/bin/env bash
# End to end: the default case, shortened, writes VTK that ParaView reads and a history CSV.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$granula" --version | grep -q "granula "
"$granula" info "$src/cases/cluster_collapse.toml" > "$out/info.txt"
for s in "particles                4687" "Rayleigh time" "DEM time step" "steps to end time" "estimated memory" "rayleigh_fraction = 0.2"; do
  grep -q "$s" "$out/info.txt" || { echo "info lacks: $s"; cat "$out/info.txt"; exit 1; }
done
"$granula" run "$src/cases/cluster_collapse.toml" -o "$out/run" --threads 2 \
  --set simulation.end_time=1e-4 --set output.interval=5e-5 > "$out/log.txt"
grep -q "inserted 4687 particles" "$out/log.txt"
grep -q "done:" "$out/log.txt"
test -f "$out/run/case.toml"
test -f "$out/run/particles.pvd"
test "$(ls "$out/run/vtk/" | wc -l)" -eq 3   # t = 0, 5e-5, 1e-4
head -1 "$out/run/history.csv" | grep -q "^time,kinetic_energy,elastic_energy,contacts,mean_coordination,max_overlap_over_r$"
test "$(wc -l < "$out/run/history.csv")" -ge 10
# The .vtu is well-formed XML with the promised arrays.
for a in velocity radius coordination contact_force; do grep -q "Name=\"$a\"" "$out/run/vtk/particles_00002.vtu"; done
/usr/bin/python3 - "$out/run/vtk/particles_00002.vtu" "$out/run/particles.pvd" <<'PY'
import sys, xml.etree.ElementTree as ET
for f in sys.argv[1:]: ET.parse(f)
PY
# Every run measures its granule; analyze does it again on any snapshot.
for f in granule.json radial_profile.csv cross_section.csv; do test -s "$out/run/$f"; done
grep -q '"packing_density_hull"' "$out/run/granule.json"
cp "$out/run/granule.json" "$out/granule_before.json"
"$granula" analyze "$out/run" --snapshot "$out/run/vtk/particles_00001.vtu" | grep -q "packing density"
test -s "$out/run/analysis/particles_00001/granule.json"
cmp "$out/run/granule.json" "$out/granule_before.json" # the run's own granule stays
# analyze of the last snapshot measures the granule the run measured in memory (the positions
# go through the .vtu's digits): the same packing densities, cluster and coordination.
"$granula" analyze "$out/run" --snapshot "$out/run/vtk/particles_00002.vtu" -o "$out/again" > /dev/null
/usr/bin/python3 - "$out/run/granule.json" "$out/again/granule.json" <<'PY'
import json, sys
run, again = (json.load(open(f)) for f in sys.argv[1:])
for k in ("packing_density_hull", "packing_density_equivalent_sphere", "mean_coordination",
          "outer_radius", "radius_of_gyration"):
    assert abs(again[k] - run[k]) <= 1e-6 * abs(run[k]), (k, run[k], again[k])
for k in ("particles", "granule_particles", "strays"):
    assert again[k] == run[k], (k, run[k], again[k])
PY
# The resolved case runs again as given.
"$granula" info "$out/run/case.toml" > /dev/null
echo "run_dem_case ok"
