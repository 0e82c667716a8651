#!/usr/bin/env bash
# A run stopped at a checkpoint and continued with --restart ends bit for bit where a straight
# run ends.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
sed -e 's/^diameter = .*/diameter = 200e-6/' "$src/cases/cluster_collapse.toml" > "$out/c.toml"
"$granula" run "$out/c.toml" -o "$out/straight" --threads 2 --set simulation.end_time=1e-4 \
  --set output.interval=2e-5 > /dev/null
"$granula" run "$out/c.toml" -o "$out/split" --threads 2 --set simulation.end_time=5e-5 \
  --set output.interval=2e-5 > /dev/null
test -f "$out/split/checkpoint.bin"
cp "$out/split/granule.json" "$out/first_granule.json"
"$granula" run "$out/split/case.toml" --restart --threads 2 --set simulation.end_time=1e-4 > "$out/log.txt"
grep -q "restarted from" "$out/log.txt"
# A finished run that goes on loses its granule.json until it ends (a sweep would take it for
# done), and writes it again then.
grep -q "its granule.json is written again when it ends" "$out/log.txt"
# The run's case.toml now says what the run went on with (a later restart without the --set
# keeps it), and still names the case it started from.
head -1 "$out/split/case.toml" | grep -q "^# resolved from $out/c.toml$"
grep -q "^# restarted with changes: simulation.end_time: 5e-05 -> 0.0001$" "$out/split/case.toml"
grep -Eq "^end_time = 0.0001( |$)" "$out/split/case.toml"
# The granule's wall time is the whole run's: the restart adds to the first part's.
wall() { grep -o '"wall_time": [0-9.e+-]*' "$1" | cut -d' ' -f2; }
awk -v a="$(wall "$out/first_granule.json")" -v b="$(wall "$out/split/granule.json")" 'BEGIN { exit !(b > a) }'
grep -q "since the restart" "$out/log.txt"
# A restart with nothing left to do adds (almost) nothing to it, and loses nothing of it.
cp "$out/split/granule.json" "$out/second_granule.json"
"$granula" run "$out/split/case.toml" --restart --threads 2 > "$out/log2.txt"
if grep -q "restart changes" "$out/log2.txt"; then exit 1; fi
awk -v a="$(wall "$out/second_granule.json")" -v b="$(wall "$out/split/granule.json")" 'BEGIN { exit !(b >= a) }'
diff <(tail -1 "$out/straight/history.csv") <(tail -1 "$out/split/history.csv")
# The split run has one snapshot more (at its first end); the last ones are identical.
last() { grep -o 'file="[^"]*"' "$1/particles.pvd" | tail -1 | cut -d'"' -f2; }
test "$(grep -c DataSet "$out/split/particles.pvd")" -eq 7
cmp "$out/straight/$(last "$out/straight")" "$out/split/$(last "$out/split")"
# A restart goes on with the run's own case, even where the case file it names was edited since
# (a sweep restarts its runs from the base case): it says so, and ends as the straight run.
"$granula" run "$out/c.toml" -o "$out/edited" --threads 2 --set simulation.end_time=5e-5 \
  --set output.interval=2e-5 > /dev/null
sed -i 's/^damping = .*/damping = 0.05/' "$out/c.toml"
"$granula" run "$out/c.toml" -o "$out/edited" --restart --threads 2 --set simulation.end_time=1e-4 > "$out/elog.txt"
grep -q "now differs from the run's case.toml in particles.damping" "$out/elog.txt"
grep -q "^restart changes simulation.end_time: 5e-05 -> 0.0001$" "$out/elog.txt"
diff <(tail -1 "$out/straight/history.csv") <(tail -1 "$out/edited/history.csv")
# A case file that no longer reads does not block the restart: the run's own case.toml goes on.
"$granula" run "$out/c.toml" -o "$out/broken" --threads 2 --set simulation.end_time=5e-5 \
  --set output.interval=2e-5 > /dev/null
cp "$out/c.toml" "$out/c_good.toml"
echo "not_a_key = 1" >> "$out/c.toml"
"$granula" run "$out/c.toml" -o "$out/broken" --restart --threads 2 --set simulation.end_time=1e-4 > "$out/blog.txt"
grep -q "does not read" "$out/blog.txt"
cp "$out/c_good.toml" "$out/c.toml"
# A data file named relative to the case is found again when the run restarts from its own
# case.toml, in another folder.
mkdir -p "$out/data" "$out/deep/runs"
cat > "$out/data/p.data" <<'DATA'
LAMMPS data file

3 atoms
1 atom types

Atoms

1 1 2e-05 2000 4.9e-4 5e-4 5e-4
2 1 2e-05 2000 5.1e-4 5e-4 5e-4
3 1 2e-05 2000 5e-4 5.19e-4 5e-4
DATA
sed -e 's|^\[insertion\]|[insertion]\npositions_file = "p.data"|' -e '/^solid_fraction/d' "$out/c.toml" > "$out/data/pf.toml"
"$granula" run "$out/data/pf.toml" -o "$out/deep/runs/pf" --threads 1 --set simulation.end_time=5e-5 \
  --set output.interval=2e-5 > /dev/null
grep -q 'positions_file = "../../../data/p.data"' "$out/deep/runs/pf/case.toml"
"$granula" run "$out/deep/runs/pf/case.toml" --restart --threads 1 --set simulation.end_time=1e-4 > /dev/null
# A restart naming a case of another type is refused, naming both.
if msg=$("$granula" run "$src/tests/cases/tiny_drop.toml" -o "$out/split" --restart 2>&1); then
  echo "a drying case restarted a DEM run"; exit 1; fi
grep -q 'is a "drying" case, the run in .* a "dem" one' <<<"$msg" || { echo "message: $msg"; exit 1; }
# A restart with another DEM step goes on with it and ends on the end time (the last step
# reaches at most one step past it), also at a later restart that keeps the new step. (The
# steps were counted from t = 0 with the new step: this run would have ended near 1.25e-4.)
"$granula" run "$out/c_good.toml" -o "$out/dt" --threads 2 --set simulation.end_time=5e-5 \
  --set output.interval=2e-5 > /dev/null
"$granula" run "$out/dt/case.toml" --restart --threads 2 --set simulation.end_time=1e-4 \
  --set dem.time_step=5e-8 > "$out/dtlog.txt"
grep -q "^note: the DEM step changes at the restart from 3.792730e-07 s to 5.000000e-08 s" "$out/dtlog.txt" ||
  { cat "$out/dtlog.txt"; exit 1; }
ends_near() { awk -F, -v T="$2" 'END { exit !($1 >= T * (1 - 1e-12) && $1 < T + 5e-8) }' "$1"; }
ends_near "$out/dt/history.csv" 1e-4 || { tail -1 "$out/dt/history.csv"; exit 1; }
"$granula" run "$out/dt/case.toml" --restart --threads 2 --set simulation.end_time=1.5e-4 > "$out/dtlog2.txt"
if grep -q "DEM step changes" "$out/dtlog2.txt"; then echo "the step changed again"; exit 1; fi
ends_near "$out/dt/history.csv" 1.5e-4 || { tail -1 "$out/dt/history.csv"; exit 1; }
echo "restart ok"
