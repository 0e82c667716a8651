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
# The momentum budget under gravity: its terms add up to the fluid's change of momentum (to the
# file's 10 digits), and gravity's impulse is -g M t, M the mass of liquid and gas in the 1 mm box.
"$granula" run "$c" -o "$out/budget" --set simulation.end_time=1e-4 --set output.vtk=false \
    --set output.momentum_budget=true --set 'fluid.gravity=[0.0, 0.0, -9.81]' > "$out/log" 2>&1 ||
  { echo "FAILED: budget run -> $(tail -5 "$out/log")"; fail=1; }
V=$(awk -F, 'NR==2{print $2}' "$out/budget/history.csv")
awk -F, -v V="$V" 'NR==1{for(i=1;i<=NF;i++) h[$i]=i; next} END{
  n=split("outside interface advection force viscous surface pressure",T," "); bad=0
  for(a=1;a<=3;a++){ax=substr("xyz",a,1); s=0; m=0
    for(t=1;t<=n;t++){v=$(h[T[t] "_" ax]); s+=v; m+=(v<0?-v:v)}
    d=$(h["fluid_" ax])-s; if((d<0?-d:d) > 1e-8*m+1e-30){print "budget does not close on " ax ": " d; bad=1}}
  M=1000.0*V+0.83*(1e-9-V); want=-9.81*M*$1; got=$(h["force_z"])
  if(((got-want)<0?want-got:got-want) > 0.01*(want<0?-want:want)){print "gravity impulse " got " against " want; bad=1}
  exit bad}' "$out/budget/momentum_budget.csv" || { echo "FAILED: fluid momentum budget"; fail=1; }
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
