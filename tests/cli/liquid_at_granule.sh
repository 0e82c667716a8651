#!/usr/bin/env bash
# The liquid that still wets the granule (history's and granule.json's liquid_at_granule): the
# part of the liquid left in the cells within r + dx of the largest cluster's particles. A
# granule of three particles in contact, in the gas clear of the tiny drop, has none of it; a
# granule inside the drop has most of the drop's once its particles have gathered, and never
# more than the liquid left. (Where a drop met a wall, it tells when the granule dried while
# films stayed on the walls.) The stall check uses it to end a run on a dry, settled granule.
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
"$granula" run "$out/gas.toml" -o "$out/g" --threads 1 --set simulation.end_time=3e-4 \
  --set drying.dry_granule_window=0 > "$out/log.txt"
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
# analyze of the last snapshot takes it from the history row of that time: the run's own value
# is removed first, so that it cannot fill in.
sed -i '/"liquid_at_granule"/d' "$out/in/granule.json"
"$granula" analyze "$out/in" > /dev/null 2>&1
python3 - "$out/in" <<'PY'
import csv, json, sys
d = sys.argv[1]
g = json.load(open(d + "/granule.json"))
last = list(csv.DictReader(open(d + "/history.csv")))[-1]
assert abs(g["liquid_at_granule"] - float(last["liquid_at_granule"])) <= 1e-5 * g["liquid_at_granule"], (g, last)
PY
# A history without the column (a run of an earlier version): no figure, rather than a wrong one.
cut -d, -f1-28 "$out/in/history.csv" > "$out/h.csv" && mv "$out/h.csv" "$out/in/history.csv"
sed -i '/"liquid_at_granule"/d' "$out/in/granule.json"
"$granula" analyze "$out/in" > /dev/null 2>&1
if grep -q '"liquid_at_granule"' "$out/in/granule.json"; then echo "liquid_at_granule from nowhere"; exit 1; fi
# With the stall check, a dry granule whose size has settled ends the run at a window's end
# though the drop still loses more than the liquid limit (here 10^-6 of itself a window):
# drying.end_when_granule_dry. Judged at the stall window's ends alone (dry_granule_window = 0),
# the gas granule ends at the second, 4e-4 s. By default it is also judged over windows of 0.05
# of the drying time (half the stall window here), along a line through at least 10 history
# rows: with a row every 1e-5 s it ends at 2e-4 s; with the tiny drop's row every 1e-4 s, a
# short window has too few rows to judge by, and the stall window's ends decide (below, the
# sweep's run).
loose=(--set drying.stall_window=0.1 --set drying.stall_liquid_loss=1e-6 --set drying.stall_shrinkage=0.002)
"$granula" run "$out/gas.toml" -o "$out/d0" --threads 1 "${loose[@]}" --set drying.dry_granule_window=0 > "$out/d0log.txt"
grep -q "^the granule is dry and settled: over the last 0.0002 s its radius of gyration moved by .* of itself (below drying.stall_shrinkage = 0.002), and less than drying.end_liquid_fraction = 0.001 of the drop's liquid lies within a cell of it. 70.70 % of the drop's liquid is left, 0 % of that in the cells along the box's walls; it lost 0.164 of itself over that span." "$out/d0log.txt" ||
  { cat "$out/d0log.txt"; exit 1; }
grep -q "^stalled (the granule dry) at t = 4.0000e-04 s" "$out/d0log.txt"
fine=(--set output.history_interval=1e-5)
"$granula" run "$out/gas.toml" -o "$out/d" --threads 1 "${loose[@]}" "${fine[@]}" > "$out/dlog.txt"
grep -q "^the granule is dry and settled: over the last 0.0001 s its radius of gyration moved by .* of itself along a line fitted through its 11 history rows, with a standard error of .* (that change and twice its error below drying.stall_shrinkage = 0.002), and less than drying.end_liquid_fraction = 0.001 of the drop's liquid lies within a cell of it. 84.53 % of the drop's liquid is left, 0 % of that in the cells along the box's walls; it lost 0.0852 of itself over that span." "$out/dlog.txt" ||
  { cat "$out/dlog.txt"; exit 1; }
grep -q "^stalled (the granule dry) at t = 2.0000e-04 s" "$out/dlog.txt"
grep -q '"stalled": 1,' "$out/d/granule.json" && grep -q '"granule_dry": 1,' "$out/d/granule.json"
grep -q '"wall_films_left": 0,' "$out/d/granule.json"
grep -q '"dry": 0,' "$out/d/granule.json"
# The short windows' check is in the checkpoint: a run stopped at a window's end ends where the
# run in one piece does, to the same rows; the ended run restarted ends at once.
"$granula" run "$out/gas.toml" -o "$out/split" --threads 1 "${loose[@]}" "${fine[@]}" --set simulation.end_time=1e-4 > /dev/null
"$granula" run "$out/split/case.toml" --restart --threads 1 --set simulation.end_time=3e-4 > "$out/splitlog.txt"
grep -q "^stalled (the granule dry) at t = 2.0000e-04 s" "$out/splitlog.txt" || { cat "$out/splitlog.txt"; exit 1; }
cmp "$out/d/history.csv" "$out/split/history.csv"
# Stopped within a window (at a history row), the window's fit so far goes on from the
# checkpoint; and a stretch run without the short windows (another window, so no state for
# them) goes on from the history's rows: both end where the run in one piece does.
"$granula" run "$out/gas.toml" -o "$out/mid" --threads 1 "${loose[@]}" "${fine[@]}" --set simulation.end_time=1.2e-4 > /dev/null
"$granula" run "$out/mid/case.toml" --restart --threads 1 --set simulation.end_time=3e-4 > "$out/midlog.txt"
grep -q "^stalled (the granule dry) at t = 2.0000e-04 s" "$out/midlog.txt" || { cat "$out/midlog.txt"; exit 1; }
cmp "$out/d/history.csv" "$out/mid/history.csv"
"$granula" run "$out/gas.toml" -o "$out/none" --threads 1 "${loose[@]}" "${fine[@]}" --set simulation.end_time=1.2e-4 \
  --set drying.dry_granule_window=0 > /dev/null
"$granula" run "$out/none/case.toml" --restart --threads 1 --set simulation.end_time=3e-4 \
  --set drying.dry_granule_window=0.05 > "$out/nonelog.txt"
grep -q "^stalled (the granule dry) at t = 2.0000e-04 s" "$out/nonelog.txt" || { cat "$out/nonelog.txt"; exit 1; }
cmp "$out/d/history.csv" "$out/none/history.csv"
"$granula" run "$out/d/case.toml" --restart --threads 1 > "$out/againlog.txt"
grep -q "^stalled (the granule dry) at t = 2.0000e-04 s: 40 fluid steps" "$out/againlog.txt" || { cat "$out/againlog.txt"; exit 1; }
# Out of range: refused before the run, naming the key.
if "$granula" run "$out/gas.toml" -o "$out/bad" --set drying.dry_granule_window=0.001 > "$out/bad.txt" 2>&1; then
  echo "a window of 0.001 accepted"; exit 1
fi
grep -q "drying.dry_granule_window" "$out/bad.txt" || { cat "$out/bad.txt"; exit 1; }
"$granula" run "$out/gas.toml" -o "$out/doff" --threads 1 "${loose[@]}" "${fine[@]}" \
  --set drying.end_when_granule_dry=false --set simulation.end_time=6e-4 > "$out/dofflog.txt"
grep -q "^end time reached at t = 6.0000e-04 s" "$out/dofflog.txt" || { cat "$out/dofflog.txt"; exit 1; }
grep -q '"stalled": 0,' "$out/doff/granule.json"
if grep -q '"granule_dry"' "$out/doff/granule.json"; then echo "granule_dry with the check off"; exit 1; fi
"$granula" run "$out/d/case.toml" --restart --threads 1 --set drying.end_when_granule_dry=false \
  --set simulation.end_time=6e-4 > "$out/drelog.txt"
grep -q "^end time reached at t = 6.0000e-04 s" "$out/drelog.txt" || { cat "$out/drelog.txt"; exit 1; }
cmp "$out/d/history.csv" "$out/doff/history.csv" || { diff "$out/d/history.csv" "$out/doff/history.csv" | head; exit 1; }
# Runs that share a start side by side (scripts/plot_runs.py, the figure of docs/RESULTS.md's
# wall tear); a column the histories lack is refused by name.
py=python3; [ -x /usr/bin/python3 ] && py=/usr/bin/python3
"$py" "$src/scripts/plot_runs.py" "$out/runs.png" particle_kinetic_energy:log,liquid_left 0 6e-4 \
  "stopped on its dry granule=$out/d" "gone on=$out/doff" > /dev/null
test -s "$out/runs.png"
if "$py" "$src/scripts/plot_runs.py" "$out/bad.png" no_such_column 0 6e-4 "a=$out/d" 2> "$out/badplot.txt"; then
  echo "a missing column was taken"; exit 1
fi
grep -q "no column no_such_column" "$out/badplot.txt" || { cat "$out/badplot.txt"; exit 1; }
if "$py" "$src/scripts/plot_runs.py" "$out/bad.png" liquid_left 1 2 "a=$out/d" 2> "$out/badplot.txt"; then
  echo "a window without rows was taken"; exit 1
fi
grep -q "no row between t = 1 and 2 s" "$out/badplot.txt" || { cat "$out/badplot.txt"; exit 1; }
# A study's report says how it ended.
cat > "$out/study.toml" <<'TOML'
[study]
base = "gas.toml"
[fixed]
"drying.stall_window" = 0.1
"drying.stall_liquid_loss" = 1e-6
"drying.stall_shrinkage" = 0.002
[[rows]]
"particles.cohesion_wet" = 75e3
TOML
"$granula" sweep "$out/study.toml" -o "$out/s" --threads 1 > /dev/null
grep -q "| stalled, the granule dry and settled, with 71 % of its liquid left, 0 % of it on the box's walls |" "$out/s/REPORT.md" ||
  { cat "$out/s/REPORT.md"; exit 1; }
# A run that ended on wall films (granule.json's wall_films_left, as the drag study's 10 sigma0
# runs did) is told apart from a slow stall in the report; no small case leaves liquid only on
# a wall, so the collect step reads this run's record so marked.
runs=("$out"/s/*/granule.json)
[ ${#runs[@]} = 1 ] || { echo "expected one run in the study: ${runs[*]}"; exit 1; }
run=$(basename "$(dirname "${runs[0]}")")
sed -i -e 's/"granule_dry": 1,/"granule_dry": 0,/' -e 's/"wall_films_left": 0,/"wall_films_left": 1,/' "$out/s/$run/granule.json"
"$granula" sweep "$out/study.toml" -o "$out/s" --collect > /dev/null
grep -q "| stalled, only wall films left and the granule settled, with 71 % of its liquid left, 0 % of it on the box's walls |" "$out/s/REPORT.md" ||
  { cat "$out/s/REPORT.md"; exit 1; }
# analyze of the last snapshot keeps what the run recorded (written elsewhere, so that the
# run's own file cannot pass for it).
"$granula" analyze "$out/s/$run" -o "$out/s_analyzed" > "$out/s_analyzed.txt" 2>&1 ||
  { cat "$out/s_analyzed.txt"; exit 1; }
grep -q '"wall_films_left": 1,' "$out/s_analyzed/granule.json" || { cat "$out/s_analyzed/granule.json"; exit 1; }
sed -i '/"wall_films_left"/d' "$out/s/$run/granule.json"
"$granula" sweep "$out/study.toml" -o "$out/s" --collect > /dev/null
grep -q "| stalled with 71 % of its liquid left, 0 % of it on the box's walls |" "$out/s/REPORT.md" ||
  { cat "$out/s/REPORT.md"; exit 1; }
echo "liquid at granule ok"
