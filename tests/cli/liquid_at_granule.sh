#!/usr/bin/env bash
# The liquid that still wets the granule (history's and granule.json's liquid_at_granule): the
# part of the liquid left in the cells within r + dx of the largest cluster's particles. A
# granule of three particles in contact, in the gas clear of the tiny drop, has none of it; a
# granule inside the drop has most of the drop's once its particles have gathered, and never
# more than the liquid left. (Where a drop met a wall, it tells when the granule dried while
# films stayed on the walls.)
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cat > "$out/p.data" <<'DATA'
a granule in the gas, away from the drop

3 atoms
1 atom types

Atoms

1 1 2e-05 2000 20e-6 20e-6 130e-6
2 1 2e-05 2000 39.8e-6 20e-6 130e-6
3 1 2e-05 2000 29.9e-6 37.2e-6 130e-6
DATA
sed -e 's|^\[insertion\]|[insertion]\npositions_file = "p.data"|' -e '/^solid_fraction/d' \
  -e '/^region/d' "$src/tests/cases/tiny_drop.toml" > "$out/gas.toml"
"$granula" run "$out/gas.toml" -o "$out/g" --threads 1 --set simulation.end_time=3e-4 > "$out/log.txt"
grep -q '"liquid_at_granule": 0,' "$out/g/granule.json" || { cat "$out/g/granule.json"; exit 1; }
grep -q '"granule_particles": 3,' "$out/g/granule.json"
python3 - "$out/g/history.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, len(rows)
for r in rows:
    assert float(r["liquid_at_granule"]) == 0.0, r
    assert float(r["liquid_left"]) > 0.7, r
PY
"$granula" run "$src/tests/cases/tiny_drop.toml" -o "$out/in" --threads 1 --set simulation.end_time=3e-4 > /dev/null
python3 - "$out/in/history.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    assert 0 <= float(r["liquid_at_granule"]) <= float(r["liquid_left"]) * (1 + 1e-12), r
last = rows[-1]
assert float(last["liquid_at_granule"]) > 0.5 * float(last["liquid_left"]), last
PY
# granule.json has the last row's value; analyze of the last snapshot keeps it.
python3 - "$out/in" <<'PY'
import csv, json, sys
d = sys.argv[1]
g = json.load(open(d + "/granule.json"))
last = list(csv.DictReader(open(d + "/history.csv")))[-1]
assert abs(g["liquid_at_granule"] - float(last["liquid_at_granule"])) <= 1e-5 * g["liquid_at_granule"], (g, last)
PY
"$granula" analyze "$out/in" > /dev/null 2>&1
python3 -c "import json, sys; g = json.load(open(sys.argv[1])); sys.exit(not g['liquid_at_granule'] > 0)" "$out/in/granule.json"
echo "liquid at granule ok"
