#!/usr/bin/env bash
# A sweep tries a run that blew up once more, from its last checkpoint, with solver.cfl at 2/3
# of its value (written into the run's case.toml, so a later resume keeps it), or from the start
# where it has none; a run that blows up again is reported failed; --no-retry leaves it at the
# first failure.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# A study of one run: FILE BASE KEY VALUE.
one_row_study() { printf '[study]\nbase = "%s"\n[[rows]]\n"%s" = %s\n' "$2" "$3" "$4" > "$1"; }
# The tiny drop under a gravity no step the capillary limit allows can carry: it blows up on
# its first step, before any checkpoint, at any solver.cfl (the first step starts at rest), so
# the second try starts again and fails too.
sed -e 's/^\[fluid\]$/[fluid]\ngravity = [0.0, 0.0, -1e7]/' "$src/tests/cases/tiny_drop.toml" > "$out/heavy.toml"
grep -q "^gravity = " "$out/heavy.toml"
one_row_study "$out/study.toml" heavy.toml particles.cohesion_wet 75e3
set +e
"$granula" sweep "$out/study.toml" -o "$out/s" --threads 1 > "$out/log.txt" 2>&1
rc=$?
set -e
test "$rc" -ne 0 || { echo "a sweep with a failed run returned 0"; exit 1; }
run="$out/s/cohesion_wet-75000.0"
grep -q "run cohesion_wet-75000.0 blew up (see $run/log.txt); trying it once more from the start with solver.cfl=0.2$" "$out/log.txt" ||
  { cat "$out/log.txt"; exit 1; }
grep -q "run cohesion_wet-75000.0 failed" "$out/log.txt"
test "$(grep -c "blow-up at fluid step" "$run/log.txt")" -eq 2
# The second try ran with the smaller step, and the run's case.toml keeps it.
grep -Eq "^cfl = 0.2( |$)" "$run/case.toml" || { grep -n "cfl" "$run/case.toml"; exit 1; }
grep -q "^| \[cohesion_wet-75000.0\](cohesion_wet-75000.0/) | 75000.0 | unfinished" "$out/s/REPORT.md"
# A study that sets solver.cfl itself is not retried: a resume would set it back.
cat > "$out/fixed.toml" <<'TOML'
[study]
base = "heavy.toml"
[fixed]
"solver.cfl" = 0.3
[[rows]]
"particles.cohesion_wet" = 75e3
TOML
set +e
"$granula" sweep "$out/fixed.toml" -o "$out/f" --threads 1 > "$out/flog.txt" 2>&1
rc=$?
set -e
test "$rc" -ne 0 || { echo "a sweep with a failed run returned 0 (cfl fixed)"; exit 1; }
grep -q "run cohesion_wet-75000.0 blew up on the CFL check; not tried again, as the study sets solver.cfl itself" "$out/flog.txt" ||
  { cat "$out/flog.txt"; exit 1; }
test "$(grep -c "blow-up at fluid step" "$out/f/cohesion_wet-75000.0/log.txt")" -eq 1
# Without retries: one try.
set +e
"$granula" sweep "$out/study.toml" -o "$out/n" --threads 1 --no-retry > "$out/nlog.txt" 2>&1
rc=$?
set -e
test "$rc" -ne 0 || { echo "a sweep with a failed run returned 0 (--no-retry)"; exit 1; }
if grep -q "trying it once more" "$out/nlog.txt"; then echo "--no-retry retried"; exit 1; fi
test "$(grep -c "blow-up at fluid step" "$out/n/cohesion_wet-75000.0/log.txt")" -eq 1
# An overlap blow-up is tried again the same way: here a wet cohesion 200 times the case's pulls
# the particles into each other and into the walls within 0.1 ms at any step.
sed -e 's/^cohesion_wet = 75e3$/cohesion_wet = 3e7/' "$src/tests/cases/tiny_drop.toml" > "$out/sticky.toml"
grep -q "^cohesion_wet = 3e7$" "$out/sticky.toml"
one_row_study "$out/sticky_study.toml" sticky.toml particles.cohesion_dry 150e3
set +e
"$granula" sweep "$out/sticky_study.toml" -o "$out/o" --threads 1 > "$out/olog.txt" 2>&1
rc=$?
set -e
test "$rc" -ne 0 || { echo "a sweep with a failed run returned 0 (overlap)"; exit 1; }
run="$out/o/cohesion_dry-150000.0"
grep -q "blow-up at fluid step .*: an overlap reached" "$run/log.txt" || { cat "$run/log.txt"; exit 1; }
grep -q "run cohesion_dry-150000.0 blew up (see $run/log.txt); trying it once more from the start with solver.cfl=0.2$" "$out/olog.txt" ||
  { cat "$out/olog.txt"; exit 1; }
test "$(grep -c "blow-up at fluid step .*: an overlap reached" "$run/log.txt")" -eq 2
grep -q "run cohesion_dry-150000.0 failed" "$out/olog.txt"
# From a checkpoint: a run that stopped at t = 3e-4 (its granule.json gone, as after an
# interrupt) and whose case was made to blow up from there. The sweep resumes it from the
# checkpoint, and the second try starts from that checkpoint again, with the smaller step.
sed -e 's/^end_time = 0.02/end_time = 3e-4/' "$src/tests/cases/tiny_drop.toml" > "$out/light.toml"
one_row_study "$out/resumed.toml" light.toml particles.cohesion_wet 75e3
"$granula" sweep "$out/resumed.toml" -o "$out/c" --threads 1 > /dev/null
run="$out/c/cohesion_wet-75000.0"
test -f "$run/checkpoint.bin" && rm "$run/granule.json"
# The restart keeps the run's case.toml: the later end time and the gravity go there.
sed -i -e 's/^end_time = 0.0003 /end_time = 0.02 /' \
  -e '/^\[fluid\]$/,/^\[/s/^gravity = \[0.0, 0.0, 0.0\]/gravity = [0.0, 0.0, -1e7]/' "$run/case.toml"
grep -q "^gravity = \[0.0, 0.0, -1e7\]" "$run/case.toml" && grep -q "^end_time = 0.02 " "$run/case.toml"
set +e
"$granula" sweep "$out/resumed.toml" -o "$out/c" --threads 1 > "$out/clog.txt" 2>&1
rc=$?
set -e
test "$rc" -ne 0 || { echo "a sweep with a failed run returned 0"; exit 1; }
grep -q "run cohesion_wet-75000.0 blew up (see $run/log.txt); trying it once more from its last checkpoint with solver.cfl=0.2$" "$out/clog.txt" ||
  { cat "$out/clog.txt"; exit 1; }
grep -q "run cohesion_wet-75000.0 failed" "$out/clog.txt"
test "$(grep -c "^restarted from $run/checkpoint.bin at t = 3.000000e-04 s" "$run/log.txt")" -eq 2
test "$(grep -c "blow-up at fluid step" "$run/log.txt")" -eq 2
grep -Eq "^cfl = 0.2( |$)" "$run/case.toml" || { grep -n "cfl" "$run/case.toml"; exit 1; }
echo "sweep retry ok"
