#!/usr/bin/env bash
# The shipped quick study (cases/study_quick.toml: wet cohesion x surface tension on the quick
# drying case) end to end through granula sweep, reduced with --set to a faster evaporation:
# six drying runs, results.csv, the two figures and REPORT.md; a resume with another --set
# is refused.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
reduce=(--set evaporation.speedup=32)
"$granula" sweep "$src/cases/study_quick.toml" -o "$out/s" -j 2 --threads 2 "${reduce[@]}" > "$out/log.txt"
test "$(grep -c ',done,' "$out/s/results.csv")" -eq 6
head -1 "$out/s/results.csv" | grep -q "^run,status,fluid.surface_tension,particles.cohesion_wet,"
test -s "$out/s/packing_density.png"; test -s "$out/s/cross_sections.png"
grep -q "cross_sections.png" "$out/s/REPORT.md"; grep -q "evaporation.speedup" "$out/s/REPORT.md"
# Every run dried to a granule with a packing density a random packing can have.
col=$(head -1 "$out/s/results.csv" | tr ',' '\n' | grep -n '^packing_density_hull$' | cut -d: -f1)
tail -n +2 "$out/s/results.csv" | cut -d, -f"$col" | while read -r phi; do
  awk -v p="$phi" 'BEGIN { exit !(p > 0.2 && p < 0.74) }' || { echo "packing $phi"; exit 1; }
done
# Every run's resolved case has the --set value.
test -z "$(grep -L 'speedup = 32' "$out"/s/*/case.toml)"
# The same directory with another --set would mix two studies: refused, nothing runs.
if "$granula" sweep "$src/cases/study_quick.toml" -o "$out/s" > "$out/bad.txt" 2>&1; then
  echo "a resume with another --set was accepted"; exit 1
fi
grep -q "swept with --set" "$out/bad.txt"
# An axis cannot be set.
if "$granula" sweep "$src/cases/study_quick.toml" -o "$out/t" --set fluid.surface_tension=1e-3 > "$out/bad2.txt" 2>&1; then
  echo "--set of an axis was accepted"; exit 1
fi
grep -q "is an axis of the study" "$out/bad2.txt"
echo "study_quick ok"
