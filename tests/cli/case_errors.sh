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
expect "^error: --set: drop.diameter = 0.0002: the drop does not fit in the box about its centre: allowed (0, 0.00016\] m" info "$tiny" --set drop.diameter=200e-6
expect "drop.diameter = 0.0002: the drop does not fit in the box" run "$tiny" -o "$out/y" --set drop.diameter=200e-6
# A centre given by --set, with the file's diameter: the diameter that fits about it, and where
# the centre came from.
expect "tiny_drop.toml:16: drop.diameter = 8e-05: the drop does not fit in the box about its centre drop.centre = \[2e-05, 8e-05, 8e-05\] (--set): allowed (0, 4e-05\] m" \
  info "$tiny" --set 'drop.centre=[20e-6, 80e-6, 80e-6]'
# In a study, the centre's place is the study's line.
printf '[study]\nbase = "%s"\n[axes]\n"drop.centre" = [[20e-6, 80e-6, 80e-6]]\n' "$tiny" > "$out/centre_study.toml"
expect "about its centre drop.centre = \[2e-05, 8e-05, 8e-05\] (.*centre_study.toml:4): allowed (0, 4e-05\] m" \
  sweep "$out/centre_study.toml" -o "$out/cs"
expect "drop.centre = .*: the drop's centre is not inside the box: allowed \[0, 0.00016\] x" \
  info "$tiny" --set 'drop.centre=[-1e-6, 80e-6, 80e-6]'
# A value given by --set is placed there, not on the case file.
expect "^error: --set: particles.damping = -1.0 is out of range" info "$tiny" --set particles.damping=-1
expect "^error: --set: unknown key 'particles.dampng'; did you mean 'particles.damping'" info "$tiny" --set particles.dampng=1
# A misspelt table is compared with the tables.
expect "unknown key 'particle'; did you mean 'particles'" info "$tiny" --set particle.damping=1
printf '[capilary]\ncontact_angle = 60.0\n' | cat "$tiny" - > "$out/table_typo.toml"
expect "table_typo.toml:[0-9]*: unknown key 'capilary'; did you mean 'capillary'" info "$out/table_typo.toml"
test ! -e "$out/y/case.toml" || { echo "a case that does not fit wrote its case.toml"; fail=1; }
expect "surface.mode = \"analytic\": a drying case takes the surface from the liquid field" info "$tiny" --set surface.mode=analytic
expect "particles.radius = 4e-05: particles must be smaller than the drop" info "$tiny" --set particles.radius=40e-6
grep -v "^youngs_modulus" "$c" > "$out/missing.toml"
expect "missing required key 'particles.youngs_modulus'" info "$out/missing.toml"
test ! -e "$out/x/history.csv" || { echo "a refused case started running"; fail=1; }
exit $fail
