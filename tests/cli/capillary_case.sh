#!/usr/bin/env bash
# The capillary case type end to end: an unknown surface mode lists the valid ones (exit 2), and
# the pinning case settles at r cos(Theta) in every surface mode that is exact on a plane.
set -uo pipefail
granula=$1; src=$2; out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
c="$src/cases/capillary_pinning.toml"
msg=$("$granula" run "$c" -o "$out/bad" --set surface.mode='"gradient"' 2>&1); rc=$?
if [ $rc -ne 2 ] || ! grep -q '"analytic", "alpha_gradient", "plic"' <<<"$msg"; then
  echo "FAILED: unknown mode -> rc $rc: $msg"; fail=1
fi
for mode in analytic plic; do
  "$granula" run "$c" -o "$out/$mode" --set surface.mode="\"$mode\"" > "$out/$mode.log" 2>&1 \
    || { echo "FAILED: run $mode"; cat "$out/$mode.log"; fail=1; continue; }
  # Last row of the history: h_true within 0.5 % of r of r cos(60 deg) = 5e-6 m.
  tail -1 "$out/$mode/history.csv" | awk -F, -v m="$mode" \
    '{ d = $8 - 5e-6; if (d < 0) d = -d; if (d > 5e-8) { print "FAILED: " m " h = " $8; exit 1 } }' \
    || fail=1
done
"$granula" info "$c" | grep -q "passage work W" || { echo "FAILED: info"; fail=1; }
exit $fail
