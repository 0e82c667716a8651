#!/bin/bash
# The static drop (1 mm box, 30^3, D = 500 um, eta_l = 0.1 Pa s, sigma = 70.7 mN/m) to 2 ms,
# granula and OpenFOAM's interFoam side by side on one core of the same machine.
# usage: bench/run_fluid_vs_interfoam.sh BUILD_DIR [OUT_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?build dir}" && pwd)
out=${2:-$here/peers/openfoam/results}
mkdir -p "$out"
echo "== granula (1 thread)"
/usr/bin/time -f "granula user_s=%U wall_s=%e" env OMP_NUM_THREADS=1 taskset -c 0 \
    "$build/granula" run "$here/../cases/static_drop.toml" -o "$out/granula_static_drop" \
    --set output.vtk=false 2>&1 | tee "$out/granula.log" | grep -E "done|final|user_s"
echo "== interFoam (serial)"
case="$out/interfoam_static_drop"
"$here/peers/openfoam/mkcase.sh" "$case" 1e-4 0.0707 2e-3 > /dev/null
source "$here/peers/openfoam/foamenv.sh"
( cd "$case" && /usr/bin/time -f "interFoam user_s=%U wall_s=%e" taskset -c 0 interFoam \
    > log.interFoam 2> time.txt ) || true
cat "$case/time.txt"
python3 "$here/peers/openfoam/analyse.py" "$case" "$case/log.interFoam" | tee "$out/interfoam.txt"
