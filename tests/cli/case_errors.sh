#!/usr/bin/env bash
# Bad input stops before any work, exit code 2, with a message naming the key.
set -uo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
expect() { # expect "pattern" args...
  local pat=$1; shift
  msg=$("$granula" "$@" 2>&1); rc=$?
  if [ $rc -ne 2 ] || ! grep -q -- "$pat" <<<"$msg"; then echo "FAILED: $* -> rc $rc: $msg"; fail=1; fi
}
c="$src/cases/cluster_collapse.toml"
sed 's/^radius = /raduis = /' "$c" > "$out/typo.toml"
expect "did you mean 'particles.radius'" info "$out/typo.toml"
expect "particles.poisson_ratio = 0.7 is out of range" run "$c" -o "$out/x" --set particles.poisson_ratio=0.7
expect "dem.time_step" run "$c" -o "$out/x" --set dem.time_step=1e-5
expect "coupling.reaction_lead = 1.5 is out of range: allowed \[0, 1\]" run "$src/tests/cases/tiny_drop.toml" -o "$out/x" --set coupling.reaction_lead=1.5
expect "particles.density has the wrong type" info "$c" --set 'particles.density="x"'
# Checks across keys, made by info and run alike (before any output is written).
tiny="$src/tests/cases/tiny_drop.toml"
expect "drop.diameter = 0.0002: the drop does not fit in the box" info "$tiny" --set drop.diameter=200e-6
expect "drop.diameter = 0.0002: the drop does not fit in the box" run "$tiny" -o "$out/y" --set drop.diameter=200e-6
test ! -e "$out/y/case.toml" || { echo "a case that does not fit wrote its case.toml"; fail=1; }
expect "surface.mode = \"analytic\": a drying case takes the surface from the liquid field" info "$tiny" --set surface.mode=analytic
expect "particles.radius = 4e-05: particles must be smaller than the drop" info "$tiny" --set particles.radius=40e-6
grep -v "^youngs_modulus" "$c" > "$out/missing.toml"
expect "missing required key 'particles.youngs_modulus'" info "$out/missing.toml"
test ! -e "$out/x/history.csv" || { echo "a refused case started running"; fail=1; }
exit $fail
