#!/usr/bin/env bash
# The coupled drying run from the command line, on a tiny drop: it dries, measures its
# granule, writes particles and fields; stopped and restarted it ends bit for bit the same.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
c="$src/tests/cases/tiny_drop.toml"
"$granula" info "$c" | grep -q "drying time (d2-law)"
"$granula" run "$c" -o "$out/dry" --threads 2 > "$out/log.txt"
grep -q "^dry at t = " "$out/log.txt"
for f in granule.json radial_profile.csv cross_section.csv history.csv particles.pvd fluid.pvd case.toml; do
  test -s "$out/dry/$f" || { echo "missing $f"; exit 1; }
done
grep -q '"liquid_left": 0.000' "$out/dry/granule.json"
grep -q '"box_gap_side": "[xyz][-+]"' "$out/dry/granule.json"
# analyze measures the last snapshot again, with the run's box (case.toml).
"$granula" analyze "$out/dry" > /dev/null
grep -q '"touches_box": [01]' "$out/dry/granule.json"
# ... and keeps what the run knew at that snapshot: dry, the liquid left, the times.
grep -q '"liquid_left": 0.000' "$out/dry/granule.json"
grep -q '"dry": 1' "$out/dry/granule.json"
wall=$(grep -o '"wall_time": [0-9.e+-]*' "$out/dry/granule.json" | cut -d' ' -f2)
awk -v w="$wall" 'BEGIN { exit !(w > 0.01) }'
# An earlier snapshot is measured beside the run's granule, not over it, with its own time
# and the liquid left then (from particles.pvd and history.csv).
cp "$out/dry/granule.json" "$out/granule_before.json"
"$granula" analyze "$out/dry" --snapshot "$out/dry/vtk/particles_00001.vtu" > "$out/early.txt"
cmp "$out/dry/granule.json" "$out/granule_before.json"
early="$out/dry/analysis/particles_00001/granule.json"
grep -q '"simulated_time": 0.001,' "$early"
grep -q '"dry": 0' "$early"
left=$(grep -o '"liquid_left": [0-9.e+-]*' "$early" | cut -d' ' -f2)
awk -v l="$left" 'BEGIN { exit !(l > 0.01 && l < 1) }'
grep -q "in $out/dry/analysis/particles_00001" "$out/early.txt"
# A case.toml it cannot read (here an unknown key) only costs the box: analyze still measures.
echo 'not_a_key = 1' >> "$out/dry/case.toml"
"$granula" analyze "$out/dry" 2>&1 >/dev/null | grep -q "distance to the box is not measured"
grep -q '"dry": 1' "$out/dry/granule.json" # what the run recorded stands
# Any snapshot, also of a run that wrote none of its own.
"$granula" run "$c" -o "$out/novtk" --threads 1 --set simulation.end_time=2e-4 --set output.vtk=false > /dev/null
"$granula" analyze "$out/novtk" --snapshot "$out/dry/vtk/particles_00001.vtu" -o "$out/any" > /dev/null
test -s "$out/any/granule.json"
# Its time and liquid are those of the run that wrote it (the one whose vtk/ holds it), not of a
# snapshot of the same name in RUN_DIR.
grep -q '"simulated_time": 0.001,' "$out/any/granule.json" || { cat "$out/any/granule.json"; exit 1; }
cmp <(grep '"liquid_left"' "$out/any/granule.json") <(grep '"liquid_left"' "$early")
"$granula" run "$c" -o "$out/other" --threads 1 --set simulation.end_time=2e-4 --set output.interval=1e-4 > /dev/null
"$granula" analyze "$out/other" --snapshot "$out/dry/vtk/particles_00001.vtu" -o "$out/any2" > /dev/null
grep -q '"simulated_time": 0.001,' "$out/any2/granule.json" || { cat "$out/any2/granule.json"; exit 1; }
head -1 "$out/dry/history.csv" | grep -q "^time,liquid_left,liquid_volume,mean_distance"
# A gravity the capillary step cannot carry: stopped with rc 3, naming the quantity, the step
# and the place, the last good state on disk.
set +e
"$granula" run "$c" -o "$out/boom" --set 'fluid.gravity=[0.0, 0.0, -1e7]' > /dev/null 2> "$out/boom.err"
rc=$?
set -e
test "$rc" -eq 3 || { echo "blow-up rc $rc"; cat "$out/boom.err"; exit 1; }
grep -q "blow-up at fluid step [0-9]* .*fluid speed .* m/s (CFL .*) on the [xyz]-face .*cells* (.*) at (.*) m, alpha = " "$out/boom.err" ||
  { echo "blow-up message lacks the place:"; cat "$out/boom.err"; exit 1; }
# It blew up before its first checkpoint: the way on starts again, into the same directory.
test ! -e "$out/boom/checkpoint.bin"
grep -q "no checkpoint was written yet: start again with a smaller step: granula run $out/boom/case.toml -o $out/boom --set solver.cfl=0.2" "$out/boom.err" ||
  { echo "blow-up message lacks the way on:"; cat "$out/boom.err"; exit 1; }
# One that blows up after a checkpoint goes on from it.
"$granula" run "$c" -o "$out/boom2" --threads 1 --set simulation.end_time=2e-4 > /dev/null
set +e
"$granula" run "$out/boom2/case.toml" --restart --threads 1 --set simulation.end_time=4e-4 \
  --set 'fluid.gravity=[0.0, 0.0, -1e7]' > /dev/null 2> "$out/boom2.err"
rc=$?
set -e
test "$rc" -eq 3 || { echo "blow-up after a restart: rc $rc"; cat "$out/boom2.err"; exit 1; }
grep -q "; go on from the last checkpoint with a smaller step: granula run $out/boom2/case.toml --restart --set solver.cfl=0.2" "$out/boom2.err" ||
  { echo "blow-up message lacks the way on from the checkpoint:"; cat "$out/boom2.err"; exit 1; }
test -s "$out/boom/last_good.vtu" && test -s "$out/boom/last_good.vti"
test -s "$out/boom/blow_up.vtu" && test -s "$out/boom/blow_up.vti"
# The last good state is one state: its fluid file holds alpha and its curvature only (the
# velocity and pressure of the failed step are in blow_up.vti).
grep -q 'Name="kappa"' "$out/boom/last_good.vti"
if grep -q 'Name="u"' "$out/boom/last_good.vti"; then echo "last_good.vti holds u"; exit 1; fi
grep -q 'Name="u"' "$out/boom/blow_up.vti"
grep -q "the failed step in blow_up.vtu and .vti" "$out/boom.err"
# Restart: half-way, then on to the same end, gives the same last state.
"$granula" run "$c" -o "$out/a" --threads 2 --set simulation.end_time=1e-3 > /dev/null
"$granula" run "$c" -o "$out/b" --threads 2 --set simulation.end_time=5e-4 > /dev/null
wall() { grep -o '"wall_time": [0-9.e+-]*' "$1/granule.json" | cut -d' ' -f2; }
first=$(wall "$out/b")
"$granula" run "$out/b/case.toml" --restart --threads 2 --set simulation.end_time=1e-3 > "$out/rlog.txt"
grep -q "restarted from" "$out/rlog.txt"
grep -q "since the restart" "$out/rlog.txt"
# It names what the restart changed, and only that.
grep -q "^restart changes simulation.end_time: 0.0005 -> 0.001$" "$out/rlog.txt"
test "$(grep -c "^restart changes" "$out/rlog.txt")" -eq 1
# The granule's wall time is the whole run's: the restart adds to the first part's.
awk -v a="$first" -v b="$(wall "$out/b")" 'BEGIN { exit !(b > a) }'
diff <(tail -1 "$out/a/history.csv") <(tail -1 "$out/b/history.csv")
# The same with drag on: its implicit reaction (coefficient and pull on the grid) is restored.
drag=(--set drag.enabled=true)
"$granula" run "$c" -o "$out/da" --threads 2 "${drag[@]}" --set simulation.end_time=1e-3 > /dev/null
"$granula" run "$c" -o "$out/db" --threads 2 "${drag[@]}" --set simulation.end_time=5e-4 > /dev/null
"$granula" run "$out/db/case.toml" --restart --threads 2 --set simulation.end_time=1e-3 > /dev/null
diff <(tail -1 "$out/da/history.csv") <(tail -1 "$out/db/history.csv")
# The momentum budget only watches: with it on, the same history to the bit (drag on, whose
# implicit reaction the budget books too).
"$granula" run "$c" -o "$out/dm" --threads 2 "${drag[@]}" --set output.momentum_budget=true \
  --set simulation.end_time=1e-3 > /dev/null
cmp "$out/da/history.csv" "$out/dm/history.csv"
# The same with the reaction handed on ahead (coupling.reaction_lead): the lent impulse on the
# grid is restored, and without it the restart would part from the straight run.
lead=(--set coupling.reaction_lead=0.5)
"$granula" run "$c" -o "$out/la" --threads 2 "${lead[@]}" --set simulation.end_time=1e-3 > /dev/null
"$granula" run "$c" -o "$out/lb" --threads 2 "${lead[@]}" --set simulation.end_time=5e-4 > /dev/null
"$granula" run "$out/lb/case.toml" --restart --threads 2 --set simulation.end_time=1e-3 > /dev/null
diff <(tail -1 "$out/la/history.csv") <(tail -1 "$out/lb/history.csv")
if diff -q <(tail -1 "$out/a/history.csv") <(tail -1 "$out/la/history.csv") > /dev/null; then
  echo "the lead changed nothing"; exit 1
fi
# The momentum budget's sums go on across a restart: the same last row as a straight run
# (split at 0.5 ms, a history time the straight run reaches exactly; at 0.3 ms its sum of
# intervals is 0.30000000000000003 ms, and the step sequences part in the last digits).
mb=(--set output.momentum_budget=true)
"$granula" run "$c" -o "$out/ma" --threads 1 "${mb[@]}" --set simulation.end_time=6e-4 > /dev/null
"$granula" run "$c" -o "$out/mb" --threads 1 "${mb[@]}" --set simulation.end_time=5e-4 > /dev/null
"$granula" run "$out/mb/case.toml" --restart --threads 1 --set simulation.end_time=6e-4 > /dev/null
diff <(tail -1 "$out/ma/momentum_budget.csv") <(tail -1 "$out/mb/momentum_budget.csv")
# A budget switched on at a restart starts from there, and says so.
"$granula" run "$out/b/case.toml" --restart --threads 1 "${mb[@]}" --set simulation.end_time=1.1e-3 > "$out/nb.txt"
grep -q "momentum budget starts at the restart" "$out/nb.txt"
# A restart that changes the history interval takes the new schedule at once: after 1.1 ms the
# rows fall on multiples of 0.25 ms (the old schedule's next row was 1.2 ms), each at its time or
# within the tenth of a step that a step is never cut below, then the end row.
"$granula" run "$out/b/case.toml" --restart --threads 1 --set output.history_interval=2.5e-4 --set simulation.end_time=1.8e-3 > /dev/null
on_schedule() { # rows after $2 on multiples of $3 or $5 (within 1e-6 s past one), then the end $4
  awk -F, -v after="$2" -v every="$3" -v end="$4" -v also="${5:-$3}" '
    function on(t, e,  k, d) { k = int(t / e + 1e-6); d = t - k * e; return d >= 0 && d <= 1e-6 }
    NR > 1 && $1 > after { n++; t = $1
      if (t + 0 == end + 0) ends++; else if (on(t, every) || on(t, also)) good++; else bad++ }
    END { exit !(bad == 0 && ends == 1 && good == n - 1) }' "$1"
}
on_schedule "$out/b/history.csv" 0.00111 2.5e-4 0.0018 ||
  { awk -F, 'NR > 1 { print $1 }' "$out/b/history.csv" | tail -5; exit 1; }
test "$(awk -F, 'NR > 1 && $1 > 0.00111' "$out/b/history.csv" | wc -l)" -eq 4
# Restarted exactly on a multiple of the new interval (1 ms): no second row there, the next at
# 1.25 ms; and the snapshots (output.interval) likewise: at 1.2 and 1.5 ms, then the end's (the
# old schedule's next was 2 ms, past the end).
"$granula" run "$out/a/case.toml" --restart --threads 1 --set output.history_interval=2.5e-4 --set output.interval=3e-4 --set simulation.end_time=1.6e-3 > /dev/null
test "$(awk -F, 'NR > 1 && $1 > 0.00099 && $1 < 0.00101' "$out/a/history.csv" | wc -l)" -eq 1
# (a snapshot's time has its history row too: 1.2 ms)
on_schedule "$out/a/history.csv" 0.00101 2.5e-4 0.0016 3e-4 ||
  { awk -F, 'NR > 1 { print $1 }' "$out/a/history.csv" | tail -5; exit 1; }
test "$(awk -F, 'NR > 1 && $1 > 0.00101' "$out/a/history.csv" | wc -l)" -eq 4
{ echo time; sed -n 's/.*timestep="\([^"]*\)".*/\1/p' "$out/a/particles.pvd"; } > "$out/snaps.csv"
on_schedule "$out/snaps.csv" 0.00101 3e-4 0.0016 || { cat "$out/snaps.csv"; exit 1; }
test "$(awk 'NR > 1 && $1 > 0.00101' "$out/snaps.csv" | wc -l)" -eq 3
echo "drying ok"
