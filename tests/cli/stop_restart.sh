#!/usr/bin/env bash
# A drying run stopped by SIGTERM at whatever step it has reached (as a sweep stops its runs)
# and continued with --restart ends bit for bit where a straight run ends. The stop lands
# between two steps, off the output schedule, so no step is cut for it.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
c="$src/tests/cases/tiny_drop.toml"
end=(--set simulation.end_time=3e-3)
"$granula" run "$c" -o "$out/straight" --threads 1 "${end[@]}" > /dev/null
# Stop once the run is stepping (a few history rows written), wherever it has got to then.
rows() { if [ -f "$out/split/history.csv" ]; then wc -l < "$out/split/history.csv"; else echo 0; fi; }
"$granula" run "$c" -o "$out/split" --threads 1 "${end[@]}" > "$out/first.txt" &
pid=$!
for _ in $(seq 600); do [ "$(rows)" -ge 6 ] && break; sleep 0.05; done
kill -TERM "$pid" 2> /dev/null || true
rc=0; wait "$pid" || rc=$?
test "$rc" -eq 130 || { echo "the run was not stopped mid-way (rc $rc)"; exit 1; }
grep -q "^stopped at t = " "$out/first.txt"
# A stopped run's snapshot is measured beside it: no granule.json in the run's directory,
# which would tell a sweep it had finished.
"$granula" analyze "$out/split" > /dev/null
test ! -e "$out/split/granule.json"
test -s "$out/split/analysis/particles_00000/granule.json"
grep -q -- "--restart" "$out/first.txt"
"$granula" run "$out/split/case.toml" --restart --threads 1 > "$out/second.txt"
grep -q "restarted from" "$out/second.txt"
# The whole history, not just its last row: every row after the stop is the same.
diff "$out/straight/history.csv" "$out/split/history.csv"
cmp <(grep -v wall_time "$out/straight/granule.json") <(grep -v wall_time "$out/split/granule.json")
echo "stop and restart ok ($(grep -o "stopped at t = [0-9.e+-]*" "$out/first.txt"))"
