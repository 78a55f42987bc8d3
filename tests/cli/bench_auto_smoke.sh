#!/usr/bin/env bash
# gapfill bench with auto on one small generated walker, one configuration: auto's per-gap record (chosen method,
# estimated error, measured RMSE) in the JSON and the summary lines. Seconds, not minutes. $1: gapfill, $2: shared
# data folder (unused).
set -u
source "$(dirname "$0")/lib/walker.sh"
walk=$(walker 720 2) || exit 1

"$gapfill" bench "$walk" --methods auto,rigid --lengths 60 --markers 2 --combos 1 --seed 5 \
  --json "$dir/runs.json" >"$dir/out" 2>"$dir/err" || fail "bench exited $?: $(cat "$dir/err")"
cat "$dir/out"
grep -Eq "^60 +auto +[0-9]+\.[0-9]{2} \([0-9]+\.[0-9]{2}\)$" "$dir/out" || fail "Table 6 row for auto"
grep -q "^Gaps per chosen method (auto)" "$dir/out" || fail "no table of chosen methods"
# Two middle gaps of two markers: four gaps, each with an estimate.
grep -Eq "^auto estimates: [0-4] of 4 gaps \([0-9.]+ %\) within a factor of 2 of the measured per-gap RMSE; median estimate/measured [0-9]+\.[0-9]{2}$" \
  "$dir/out" || fail "estimate summary line"
grep -Eiq "nan|inf" "$dir/out" && fail "non-finite numbers"
# rigid reports no estimates: no summary of its own, and no gaps in its JSON runs.
grep -q "^rigid estimates" "$dir/out" && fail "rigid has no estimates to summarise"
[ "$(grep -c '"method": "auto", .*"gaps": \[' "$dir/runs.json")" -eq 1 ] || fail "auto's run has no gaps record"
[ "$(grep -o '"estimated_error_mm": [0-9.e+-]*, "rmse_mm": [0-9.e+-]*' "$dir/runs.json" | wc -l)" -eq 4 ] \
  || fail "four gap records with estimate and measured RMSE: $(cat "$dir/runs.json")"
grep -q '"method": "rigid", .*"gaps"' "$dir/runs.json" && fail "rigid's run has a gaps record"
echo "ok"
