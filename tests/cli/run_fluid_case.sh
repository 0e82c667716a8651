#!/usr/bin/env bash
# The fluid case type end to end: a short static-drop run writes its outputs; bad input is
# refused naming the key; a blow-up stops with the last good state written.
set -uo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
c="$src/cases/static_drop.toml"
export OMP_NUM_THREADS=1
"$granula" run "$c" -o "$out/run" --set simulation.end_time=1e-4 --set output.interval=5e-5 \
    > "$out/log" 2>&1 || { echo "FAILED: run -> $(tail -5 "$out/log")"; fail=1; }
for f in history.csv fluid.pvd vtk/fluid_00000.vti vtk/fluid_00002.vti; do
  test -s "$out/run/$f" || { echo "FAILED: missing $f"; fail=1; }
done
grep -q 'file="vtk/fluid_00002.vti"' "$out/run/fluid.pvd" || { echo "FAILED: pvd entry"; fail=1; }
head -1 "$out/run/history.csv" | grep -q "time,liquid_volume,kinetic_energy,max_speed,interface_area" ||
  { echo "FAILED: history columns"; fail=1; }
grep -q "capillary" "$out/log" || { echo "FAILED: progress line does not name the step limit"; fail=1; }
expect() { # expect rc "pattern" args...
  local want=$1 pat=$2; shift 2
  msg=$("$granula" "$@" 2>&1); rc=$?
  if [ $rc -ne "$want" ] || ! grep -q -- "$pat" <<<"$msg"; then echo "FAILED: $* -> rc $rc: $msg"; fail=1; fi
}
expect 2 "fluid.surface_tension" run "$c" -o "$out/x" --set fluid.surface_tension=-1
expect 2 "boundary.x_low" run "$c" -o "$out/x" --set 'boundary.x_low="periodic"'
expect 2 "boundary.y_high" info "$c" --set 'boundary.y_high="slippery"'
expect 2 "drop.diameter" run "$c" -o "$out/x" --set drop.diameter=2e-3
test ! -e "$out/x/history.csv" || { echo "FAILED: a refused case started running"; fail=1; }
# A gravity far beyond what the capillary step can carry: stopped, last good state on disk.
expect 3 "blow-up at step .*[xyz]-face .*cells* (.*) at (.*) m, alpha = " run "$c" -o "$out/boom" --set 'fluid.gravity=[0.0, 0.0, -1e7]'
test -s "$out/boom/last_good.vti" || { echo "FAILED: no last_good.vti after the blow-up"; fail=1; }
"$granula" info "$c" | grep -q "drying time" || { echo "FAILED: info prints no drying time"; fail=1; }
exit $fail
