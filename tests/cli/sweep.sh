#!/usr/bin/env bash
# granula sweep end to end on a small DEM study: runs, resumes, emits SLURM, collects, refuses
# bad studies before any run.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# A short, small base case.
sed -e 's/^end_time = .*/end_time = 4e-5/' -e 's/^interval = .*/interval = 2e-5/' \
    -e 's/^diameter = .*/diameter = 200e-6/' "$src/cases/cluster_collapse.toml" > "$out/base.toml"
cat > "$out/study.toml" <<'TOML'
[study]
base = "base.toml"
[axes]
"body.central_acceleration" = [600.0, 2400.0]
"particles.cohesion_dry" = [75e3, 150e3]
[plot]
x = "body.central_acceleration"
lines = "particles.cohesion_dry"
TOML
"$granula" sweep "$out/study.toml" -o "$out/s" -j 2 --threads 2 > "$out/log1.txt"
test "$(grep -c ',done,' "$out/s/results.csv")" -eq 4
head -1 "$out/s/results.csv" | grep -q "^run,status,body.central_acceleration,particles.cohesion_dry,.*packing_density_hull"
test -s "$out/s/REPORT.md"; grep -q "cross_sections.png" "$out/s/REPORT.md"
test -s "$out/s/packing_density.png"; test -s "$out/s/cross_sections.png"
test -f "$out/s/central_acceleration-600.0__cohesion_dry-75000.0/case.toml"
# Resumable: a second call finds everything done and runs nothing.
"$granula" sweep "$out/study.toml" -o "$out/s" > "$out/log2.txt"
grep -q "4 finished already, 0 to run" "$out/log2.txt"
# An interrupted run (no granule.json) is run again.
rm "$out/s/central_acceleration-2400.0__cohesion_dry-75000.0/granule.json"
"$granula" sweep "$out/study.toml" -o "$out/s" > "$out/log3.txt"
grep -q "3 finished already, 1 to run" "$out/log3.txt"
test -f "$out/s/central_acceleration-2400.0__cohesion_dry-75000.0/granule.json"
# A run whose largest cluster holds under half of the particles (a drop torn apart) is flagged
# in the report, and crossed in the figure. (This short base case's clusters are small: the
# other runs' are set whole here, and one to 10.)
for g in "$out"/s/*/granule.json; do
  cp "$g" "$g.bak"
  n=$(sed -n 's/^  "particles": \(.*\),$/\1/p' "$g")
  sed -i "s/^  \"granule_particles\": .*,$/  \"granule_particles\": $n,/" "$g"
done
g="$out/s/central_acceleration-600.0__cohesion_dry-75000.0/granule.json"
sed -i 's/^  "granule_particles": .*,$/  "granule_particles": 10,/' "$g"
rm -f "$out/s/packing_density.png" "$out/s/cross_sections.png" # drawn again, with the cross
"$granula" sweep "$out/study.toml" -o "$out/s" --collect > /dev/null 2> "$out/collect.err"
if grep -q "failed" "$out/collect.err"; then cat "$out/collect.err"; exit 1; fi
test -s "$out/s/cross_sections.png"
grep -q "| \[central_acceleration-600.0__cohesion_dry-75000.0\](.*) | 600.0 | 75000.0 | done, its granule only .* % of the particles |" "$out/s/REPORT.md" ||
  { grep central_acceleration-600.0__cohesion_dry-75000.0 "$out/s/REPORT.md"; exit 1; }
test "$(grep -c "its granule only" "$out/s/REPORT.md")" -eq 1
# results.csv carries the verdict to the figures: the share, and torn_apart 1 for that run alone.
head -1 "$out/s/results.csv" | grep -q ",granule_share,torn_apart$"
grep -q "^central_acceleration-600.0__cohesion_dry-75000.0,done,.*,0\.[0-9]*,1$" "$out/s/results.csv" ||
  { cat "$out/s/results.csv"; exit 1; }
test "$(grep -c ",1,0$" "$out/s/results.csv")" -eq 3
test -s "$out/s/packing_density.png"
# Two studies side by side (scripts/plot_study_compare.py, the figure of docs/RESULTS.md's
# drag study), here the study and itself, its torn-apart run crossed. (Debian's interpreter,
# which has matplotlib, as granula's own figures use.)
py=python3; [ -x /usr/bin/python3 ] && py=/usr/bin/python3
"$py" "$src/scripts/plot_study_compare.py" "$out/compare.png" body.central_acceleration 600 \
  "a/a0" particles.cohesion_dry 75e3 "w/w0" "one=$out/s/results.csv" "two=$out/s/results.csv"
test -s "$out/compare.png"
if "$py" "$src/scripts/plot_study_compare.py" "$out/bad.png" body.central_acceleration 600 a \
  particles.cohesion_dry 75e3 w "$out/s/results.csv" 2> /dev/null; then
  echo "a study without its label was taken"; exit 1
fi
for g in "$out"/s/*/granule.json; do mv "$g.bak" "$g"; done
# SLURM: one array task per run, each calling granula run with its --set values.
"$granula" sweep "$out/study.toml" -o "$out/slurm" --emit slurm > /dev/null
script="$out/slurm/sweep.slurm"
grep -q "^#SBATCH --array=0-3$" "$script"
grep -q "^#SBATCH --cpus-per-task=2$" "$script" # by default; --threads sets each task's cores
"$granula" sweep "$out/study.toml" -o "$out/slurm4" --emit slurm --threads 4 > /dev/null
grep -q "^#SBATCH --cpus-per-task=4$" "$out/slurm4/sweep.slurm"
test "$(grep -c -- "--set 'body.central_acceleration=" "$script")" -eq 4
grep -q 'exec "$GRANULA" run' "$script"
bash -n "$script"
# The emitted script really runs a task (as SLURM would, with the task id set).
SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=1 GRANULA="$granula" bash "$script" > /dev/null
"$granula" sweep "$out/study.toml" -o "$out/slurm" --collect > "$out/log4.txt" || true
grep -q "collected 1 of 4" "$out/log4.txt"
test "$(grep -c ',missing,' "$out/slurm/results.csv")" -eq 3
# Explicit rows, one setting a string key: the run is named without quotes, the key reaches the
# run as a bare --set value, and the report marks the keys a row leaves to the base case.
cat > "$out/rows.toml" <<'TOML'
[study]
base = "base.toml"
[[rows]]
"particles.cohesion_dry" = 75e3
[[rows]]
"insertion.region" = "centres"
TOML
"$granula" sweep "$out/rows.toml" -o "$out/rows" --emit slurm > /dev/null
grep -q -- "--set 'insertion.region=centres'" "$out/rows/sweep.slurm"
SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=1 GRANULA="$granula" bash "$out/rows/sweep.slurm" > /dev/null
test -f "$out/rows/region-centres/granule.json"
"$granula" sweep "$out/rows.toml" -o "$out/rows" --collect > /dev/null || true
grep -q "| \[region-centres\](region-centres/) | (base case) | centres | done[^|]* |" "$out/rows/REPORT.md"
grep -q "| \[cohesion_dry-75000.0\](cohesion_dry-75000.0/) | 75000.0 | (base case) | not started |" "$out/rows/REPORT.md"
# Bad studies are refused before any run, naming the key.
bad() { # pattern, then the [axes] body
  printf '[study]\nbase = "base.toml"\n[axes]\n%s\n' "$2" > "$out/bad.toml"
  if msg=$("$granula" sweep "$out/bad.toml" -o "$out/bad" 2>&1); then echo "accepted: $2"; exit 1; fi
  grep -q -- "$1" <<<"$msg" || { echo "message lacks '$1': $msg"; exit 1; }
  test ! -d "$out/bad" || test -z "$(ls -A "$out/bad")" || { echo "a run started"; exit 1; }
}
# A value's error is placed on the study's line that gave it, not on the base case.
bad "bad.toml:4: unknown key 'particles.cohesion_dyr'; did you mean 'particles.cohesion_dry'" \
  '"particles.cohesion_dyr" = [1.0]'
bad "is an empty list" '"particles.cohesion_dry" = []'
bad "bad.toml:4: particles.poisson_ratio = 0.7 is out of range" '"particles.poisson_ratio" = [0.3, 0.7]'
# A [fixed] key that is also an axis would win over it in every run, under the axis' names.
bad "bad.toml:6: \[fixed\] sets 'particles.poisson_ratio', which the study varies" \
  "$(printf '"particles.poisson_ratio" = [0.3, 0.4]\n[fixed]\n"particles.poisson_ratio" = 0.3')"
# A value every key allows on its own, which the case's geometry does not: the second run's
# sphere of particles would stick out of the 1 mm box.
bad "insertion.diameter = 0.0015: the insertion sphere must lie inside the domain box" \
  '"insertion.diameter" = [200e-6, 1.5e-3]'
echo "sweep ok"
