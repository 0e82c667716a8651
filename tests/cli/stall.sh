#!/usr/bin/env bash
# A drying that stalls ends as stalled, with its granule measured; the check's windows go on
# across a restart, from a checkpoint that kept them or from the run's history; a sweep reports
# such a run as stalled. The tiny drop does not stall by the default limits: its windows of 0.1
# of the drying time lose 15-77 % of the liquid left. Looser limits make it stall: with a
# shrinkage of 0.002 the granule's radius of gyration moves by 0.6 % to 4 % a window until t = 1.6
# ms, by 0.04 % in the window that ends there.
set -euo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
c="$src/tests/cases/tiny_drop.toml"
loose=(--set drying.stall_window=0.1 --set drying.stall_liquid_loss=1 --set drying.stall_shrinkage=0.002)
"$granula" run "$c" -o "$out/straight" --threads 2 "${loose[@]}" > "$out/log.txt" 2> "$out/err.txt"
# Limits a drying by the d2-law could meet are taken, with a warning.
grep -q "warning: drying.stall_liquid_loss = 1 is not below the 0.146 of its liquid" "$out/err.txt" ||
  { cat "$out/err.txt"; exit 1; }
grep -q "^drying stalled: over the last 0.0002 s the liquid left" "$out/log.txt" ||
  { cat "$out/log.txt"; exit 1; }
grep -q "^stalled at t = 1.6000e-03 s" "$out/log.txt"
grep -q "granula run $out/straight/case.toml --restart --set drying.stall_window=0 goes on" "$out/log.txt"
grep -q '"dry": 0' "$out/straight/granule.json"
grep -q '"stalled": 1' "$out/straight/granule.json"
# Where the liquid left is: the message gives the granule's share as granule.json has it (a
# tiny drop clear of the walls: most of it within a cell of the granule).
at=$(sed -n 's/^  "liquid_at_granule": \(.*\),$/\1/p' "$out/straight/granule.json")
left=$(sed -n 's/^  "liquid_left": \(.*\),$/\1/p' "$out/straight/granule.json")
share=$(python3 -c "print(f'{100 * float(\"$at\") / float(\"$left\"):.0f}')")
test "$share" -ge 50 && test "$share" -le 100 || { echo "share $share"; exit 1; }
grep -q "0 % of the liquid left lies in the cells along the box's walls and $share % within a cell of the granule" "$out/log.txt" ||
  { echo "share $share"; grep "drying stalled" "$out/log.txt"; exit 1; }
# The run ended on a history row, and wrote its last snapshot there.
tail -1 "$out/straight/history.csv" | grep -q "^0.0016,"
grep -q 'timestep="0.0016"' "$out/straight/particles.pvd"
# analyze measures the last snapshot again and keeps what the run recorded.
"$granula" analyze "$out/straight" > /dev/null
grep -q '"stalled": 1' "$out/straight/granule.json"
# By the default limits the same drop dries: not stalled, and the check changed nothing of its
# history.
"$granula" run "$c" -o "$out/dry" --threads 2 > /dev/null
grep -q '"dry": 1' "$out/dry/granule.json"
grep -q '"stalled": 0' "$out/dry/granule.json"
"$granula" run "$c" -o "$out/nocheck" --threads 2 --set drying.stall_window=0 > /dev/null
cmp "$out/dry/history.csv" "$out/nocheck/history.csv"
if grep -q '"stalled"' "$out/nocheck/granule.json"; then echo "stalled written with the check off"; exit 1; fi
# Without evaporation there is no drying time to judge by: no check.
"$granula" run "$c" -o "$out/noevap" --threads 1 --set evaporation.enabled=false --set simulation.end_time=2e-4 > /dev/null
if grep -q '"stalled"' "$out/noevap/granule.json"; then echo "stalled written without evaporation"; exit 1; fi

# Stopped between two checks and restarted: the same end, to the bit. (At 5e-4 the end time
# is where the straight run's history lands, five sums of 1e-4: a run's last step ends on its
# end time, and 7e-4 is an ulp off seven sums.)
"$granula" run "$c" -o "$out/split" --threads 2 "${loose[@]}" --set simulation.end_time=5e-4 > /dev/null
grep -q '"stalled": 0' "$out/split/granule.json"
"$granula" run "$out/split/case.toml" --restart --threads 2 --set simulation.end_time=0.02 > "$out/rlog.txt"
grep -q "^stalled at t = 1.6000e-03 s" "$out/rlog.txt"
diff <(tail -1 "$out/straight/history.csv") <(tail -1 "$out/split/history.csv")
# A checkpoint without the check's state (written with it off): the restart takes the window's
# start from the history, and the run stalls where the straight one did.
"$granula" run "$c" -o "$out/old" --threads 2 --set drying.stall_window=0 --set simulation.end_time=5e-4 > /dev/null
if grep -q '"stalled"' "$out/old/granule.json"; then echo "stalled written with the check off"; exit 1; fi
"$granula" run "$out/old/case.toml" --restart --threads 2 "${loose[@]}" --set simulation.end_time=0.02 > "$out/olog.txt"
grep -q "^stalled at t = 1.6000e-03 s" "$out/olog.txt"
diff <(tail -1 "$out/straight/history.csv") <(tail -1 "$out/old/history.csv")
# With a history row every 1e-5 s, 21 rows a window, the granule's change is that of a line
# fitted through them, and the message says so. Stopped mid-window and restarted, from a
# checkpoint that kept the window's fit or from one without the check's state (the fit rebuilt
# from the history's rows), it stalls where the run in one piece does, with the same figures.
# (Their histories part at round-off at the split: the end time 5e-4 is not the sum of fifty
# 1e-5 history times.)
fine=("${loose[@]}" --set output.history_interval=1e-5)
"$granula" run "$c" -o "$out/fine" --threads 2 "${fine[@]}" > "$out/fine.txt" 2> /dev/null
"$granula" run "$c" -o "$out/fine_split" --threads 2 "${fine[@]}" --set simulation.end_time=5e-4 > /dev/null 2>&1
"$granula" run "$out/fine_split/case.toml" --restart --threads 2 --set simulation.end_time=0.02 > "$out/fine_split.txt" 2> /dev/null
"$granula" run "$c" -o "$out/fine_old" --threads 2 --set drying.stall_window=0 --set output.history_interval=1e-5 --set simulation.end_time=5e-4 > /dev/null
"$granula" run "$out/fine_old/case.toml" --restart --threads 2 "${fine[@]}" --set simulation.end_time=0.02 > "$out/fine_old.txt" 2> /dev/null
message() { grep "^drying stalled" "$1" | sed 's/ The granule is measured.*//'; }
for r in fine fine_split fine_old; do
  grep -q "radius of gyration moved by .* of itself along a line fitted through its 21 history rows, with a standard error of .* (that change and twice its error below drying.stall_shrinkage = 0.002)" "$out/$r.txt" ||
    { cat "$out/$r.txt"; exit 1; }
  grep -q "^stalled at t = 1.6000e-03 s" "$out/$r.txt" || { cat "$out/$r.txt"; exit 1; }
  diff <(message "$out/fine.txt") <(message "$out/$r.txt")
done
# The same rebuilt fit after a restart that also changes the history interval (1e-5 -> 2e-5,
# mid-window at 1.5 ms): the rows before the restart are read on the schedule they were written
# on, so the window's line goes through its first row, the 10 before the restart and the 5 after
# (read on the new schedule, every other old row would be dropped: 11 rows).
"$granula" run "$c" -o "$out/mixed" --threads 2 --set drying.stall_window=0 --set output.history_interval=1e-5 --set simulation.end_time=1.5e-3 > /dev/null 2>&1
"$granula" run "$out/mixed/case.toml" --restart --threads 2 "${loose[@]}" --set output.history_interval=2e-5 --set simulation.end_time=0.02 > "$out/mixed.txt" 2> /dev/null
grep -q "^drying stalled: .* fitted through its 16 history rows" "$out/mixed.txt" ||
  { grep "^drying stalled" "$out/mixed.txt"; exit 1; }
grep -q "^stalled at t = 1.6000e-03 s" "$out/mixed.txt"
# A run of an earlier version, whose history has no granule size and whose checkpoint kept no
# state, restarted off a window's end (the history's last row at 1.3e-3, the windows' ends at
# multiples of 2e-4): the first window end after the restart takes the reference, and the run
# stalls where the straight one did, over a whole window. First without the column at all, then
# with it continued by a later run with the check off (nan up to where that run started).
for how in absent nan; do
  "$granula" run "$c" -o "$out/$how" --threads 2 --set drying.stall_window=0 --set simulation.end_time=1.2e-3 > /dev/null
  cut -d, -f1-26 "$out/$how/history.csv" > "$out/h.csv" && mv "$out/h.csv" "$out/$how/history.csv"
  if [ "$how" = nan ]; then
    "$granula" run "$out/$how/case.toml" --restart --threads 2 --set simulation.end_time=1.3e-3 > /dev/null
    grep -q "^0.0012,.*,nan,nan$" "$out/$how/history.csv" || { tail -3 "$out/$how/history.csv"; exit 1; }
  fi
  "$granula" run "$out/$how/case.toml" --restart --threads 2 "${loose[@]}" --set simulation.end_time=0.02 > "$out/elog.txt"
  grep -q "^drying stalled: over the last 0.0002 s" "$out/elog.txt" || { cat "$out/elog.txt"; exit 1; }
  grep -q "^stalled at t = 1.6000e-03 s" "$out/elog.txt"
done
# Windows of 0.105 drying times (2.1e-4 s) do not end on the history's times: a check waits
# for the next row on them. A run split at an end time between a window's end (1.26e-3) and
# that row (1.3e-3) checks there too, not on the row its end time wrote, whether its checkpoint
# kept the check's state or not: the stall at the same time, over the same span, as the run in
# one piece (a check on the end time's row made it 0.00022 s). The figures themselves differ in
# the second digit: a run to an end time is not the first part of a longer one (its last step
# lands on the literal end time), and the particles part at round-off from there.
odd=(--set drying.stall_window=0.105 --set drying.stall_liquid_loss=1 --set drying.stall_shrinkage=0.002)
"$granula" run "$c" -o "$out/odd" --threads 2 "${odd[@]}" > "$out/odd.txt" 2> /dev/null
grep -q "^drying stalled: over the last 0.0002 s" "$out/odd.txt" || { cat "$out/odd.txt"; exit 1; }
grep -q "^stalled at t = 1.5000e-03 s" "$out/odd.txt"
"$granula" run "$c" -o "$out/odd_state" --threads 2 "${odd[@]}" --set simulation.end_time=1.28e-3 > /dev/null 2>&1
"$granula" run "$c" -o "$out/odd_hist" --threads 2 --set drying.stall_window=0 --set simulation.end_time=1.28e-3 > /dev/null
"$granula" run "$out/odd_state/case.toml" --restart --threads 2 --set simulation.end_time=0.02 > "$out/odd_state.txt" 2> /dev/null
"$granula" run "$out/odd_hist/case.toml" --restart --threads 2 "${odd[@]}" --set simulation.end_time=0.02 > "$out/odd_hist.txt" 2> /dev/null
for r in odd_state odd_hist; do
  grep -q "^drying stalled: over the last 0.0002 s" "$out/$r.txt" || { cat "$out/$r.txt"; exit 1; }
  grep -q "^stalled at t = 1.5000e-03 s" "$out/$r.txt"
done
# A stalled run restarted as it is ends at once; with other limits it is judged again at the
# next check; with the check off it dries.
cp -r "$out/straight" "$out/stricter"
rows=$(wc -l < "$out/straight/history.csv")
"$granula" run "$out/straight/case.toml" --restart --threads 2 > "$out/again.txt"
grep -q "^stalled at t = 1.6000e-03 s" "$out/again.txt"
test "$(wc -l < "$out/straight/history.csv")" -eq "$rows"
"$granula" run "$out/stricter/case.toml" --restart --threads 2 --set drying.stall_shrinkage=1e-6 > "$out/stricter.txt"
grep -q "the stall limits changed" "$out/stricter.txt"
grep -q "^dry at t = " "$out/stricter.txt"
"$granula" run "$out/straight/case.toml" --restart --threads 2 --set drying.stall_window=0 > "$out/on.txt"
grep -q "granule.json is written again when it ends" "$out/on.txt"
grep -q "^dry at t = " "$out/on.txt"
grep -q '"dry": 1' "$out/straight/granule.json"
if grep -q '"stalled"' "$out/straight/granule.json"; then echo "stalled written with the check off"; exit 1; fi

# A sweep reports the stalled run as one, with the liquid it left, and as a granule. (The
# dry-granule end is off: the tiny drop flings a satellite droplet clear of its granule, and the
# run with the tight liquid limit would end on it, not dry.)
cp "$c" "$out/tiny.toml"
cat > "$out/study.toml" <<'TOML'
[study]
base = "tiny.toml"
[axes]
"drying.stall_liquid_loss" = [0.1, 1.0]
[fixed]
"drying.stall_window" = 0.1
"drying.stall_shrinkage" = 0.002
"drying.end_when_granule_dry" = false
TOML
"$granula" sweep "$out/study.toml" -o "$out/s" -j 2 --threads 1 > "$out/slog.txt"
grep -q "^stall_liquid_loss-1.0,stalled," "$out/s/results.csv" || { cat "$out/s/results.csv"; exit 1; }
grep -q "^stall_liquid_loss-0.1,done," "$out/s/results.csv"
grep -q "| stalled with 9.7 % of its liquid left, 0 % of it on the box's walls |" "$out/s/REPORT.md" || { cat "$out/s/REPORT.md"; exit 1; }
if grep -q "not dry" "$out/s/REPORT.md"; then echo "a stalled run reported as not dry"; exit 1; fi
grep -q "(1 of them stalled: its drying stopped with liquid left, and its granule is measured as it stood; an open marker in the figure)" "$out/s/REPORT.md"
# Out of range: named, with the range.
if msg=$("$granula" run "$c" -o "$out/bad" --set drying.stall_window=0.001 2>&1); then
  echo "stall_window = 0.001 accepted"; exit 1; fi
grep -qF "drying.stall_window = 0.001 is out of range: allowed 0 (no check) or [0.01, 10]" <<<"$msg" || { echo "message: $msg"; exit 1; }
if msg=$("$granula" run "$c" -o "$out/bad" --set drying.stall_liquid_loss=0 2>&1); then
  echo "stall_liquid_loss = 0 accepted"; exit 1; fi
grep -q "drying.stall_liquid_loss" <<<"$msg" || { echo "message: $msg"; exit 1; }
echo "stall ok"
