#!/bin/bash
# Whole-case timing of a drying run over one window of simulated time, for two builds (or one)
# in turn on the same state: the case is run once to T0 (not timed, kept in a cache folder and
# reused while the case, T0 and the extra keys are the same), then each build continues it from
# that checkpoint to T1, REPS times, alternating, and the lines where its time went are printed.
# The window's last history row is compared between the builds: "same history" where it agrees
# to the bit (a change that should not touch the numerics), else both rows are shown.
# usage: bench/run_drying_window.sh CASE T0 T1 [THREADS=2] [REPS=2] [GRANULA_A] [GRANULA_B] [-- --set k=v ...]
#   e.g. bench/run_drying_window.sh cases/spray_drying.toml 0.213 0.2145 2 2 old/granula build/granula
# The state at T0 is made by GRANULA_A (default build/granula). VTK output is off throughout.
# A_SET / B_SET (environment) add --set options to one build's continuation, e.g. to compare two
# settings with one build: B_SET="--set solver.pressure_solver=aggregation" and GRANULA_B the same
# binary as GRANULA_A.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
[ $# -ge 3 ] || { sed -n '2,10p' "$0"; exit 2; }
case_file=$1; t0=$2; t1=$3; threads=${4:-2}; reps=${5:-2}
a=${6:-$root/build/granula}; b=${7:-}
shift $(($# < 7 ? $# : 7))
[ "${1:-}" = "--" ] && shift
extra=(--set output.vtk=false "$@")
for g in "$a" ${b:+"$b"}; do [ -x "$g" ] || { echo "not a granula binary: $g"; exit 1; }; done
key=$(echo "$(realpath "$case_file") $t0 ${extra[*]}" | sha1sum | cut -c1-12)
cache=$root/bench/results/drying_window_$key
if [ ! -f "$cache/checkpoint.bin" ]; then
  echo "making the state at t = $t0 s in $cache (not timed) ..."
  mkdir -p "$(dirname "$cache")"
  "$a" run "$case_file" -o "$cache" --threads "$threads" "${extra[@]}" \
    --set simulation.end_time="$t0" > "$cache.log" 2>&1 || { tail -5 "$cache.log"; exit 1; }
fi
read -ra aset <<< "${A_SET:-}"; read -ra bset <<< "${B_SET:-}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "window t = $t0 -> $t1 s, $threads threads, $(date -u '+%F %H:%M') UTC, $(nproc) cores"
for rep in $(seq "$reps"); do
  first=1
  for g in "$a" ${b:+"$b"}; do
    if [ "$g" = "$a" ] && [ "$first" = 1 ]; then name=A; sets=("${aset[@]}"); else name=B; sets=("${bset[@]}"); fi
    rm -rf "${work:?}/$name" && cp -r "$cache" "$work/$name"
    start=$(date +%s.%N)
    "$g" run "$work/$name/case.toml" --restart --threads "$threads" \
      --set simulation.end_time="$t1" "${sets[@]}" > "$work/$name.log" 2>&1 ||
      { tail -5 "$work/$name.log"; exit 1; }
    end=$(date +%s.%N)
    first=0
    awk -v n="$name" -v r="$rep" -v s="$start" -v e="$end" -v g="$g ${sets[*]}" \
      'BEGIN { printf "%s (%s) rep %d: wall %.1f s\n", n, g, r, e - s }'
    grep -E "^where the time went|^  in the fluid" "$work/$name.log" | sed 's/^/    /'
    tail -1 "$work/$name/history.csv" > "$work/$name.last"
  done
  if [ -n "$b" ]; then
    if cmp -s "$work/A.last" "$work/B.last"; then
      echo "  same history (the window's last row to the bit)"
    else
      echo "  histories differ in the window's last row:"
      cut -c1-150 "$work/A.last" | sed 's/^/    A: /'
      cut -c1-150 "$work/B.last" | sed 's/^/    B: /'
    fi
  fi
done
