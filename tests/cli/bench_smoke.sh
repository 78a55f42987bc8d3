#!/usr/bin/env bash
# gapfill bench on one small generated walker, one configuration, method linear: the tables' shape, finite numbers,
# the JSON record. Seconds, not minutes. $1: gapfill, $2: shared data folder (unused).
set -u
source "$(dirname "$0")/lib/walker.sh"
walk=$(walker 720 2) || exit 1
ext=csv

"$gapfill" bench "$walk" --methods linear --lengths 60 --markers 2 --combos 2 --seed 5 \
  --json "$dir/runs.json" >"$dir/out" 2>"$dir/err" || fail "bench exited $?: $(cat "$dir/err")"
cat "$dir/out"
grep -q "^gapfill bench: 1 trials, 2 runs per method, gaps in the middle, seed 5; RMSE per marker" "$dir/out" || fail "header"
for t in "Table 4." "Table 5." "Table 6." "Time per method"; do grep -q "^$t" "$dir/out" || fail "no $t"; done
grep -Eq "^Mean +[0-9]+\.[0-9]{2}$" "$dir/out" || fail "Table 4 mean is not a finite number"
grep -Eq "^60 +linear +[0-9]+\.[0-9]{2} \([0-9]+\.[0-9]{2}\)$" "$dir/out" || fail "Table 6 row"
grep -Eq "^linear +2 " "$dir/out" || fail "time row"
grep -Eiq "nan|inf" "$dir/out" && fail "non-finite numbers"
[ "$(grep -c '"method": "linear"' "$dir/runs.json")" -eq 2 ] || fail "JSON runs"

# Start/end gaps: linear cannot fill them; Table 7 appears and every sample is reported unfilled.
"$gapfill" bench "$walk" --methods linear --lengths 60 --markers 2 --combos 1 --where edge >"$dir/out2" 2>"$dir/err2" \
  || fail "edge bench exited $?"
grep -q "^Table 7. linear, gaps at the start or end" "$dir/out2" || fail "no Table 7"
grep -Eq "^linear +1 .* 120 of 120$" "$dir/out2" || fail "unfilled count: $(cat "$dir/out2")"

"$gapfill" bench "$walk" --methods nosuch 2>"$dir/err"
[ $? -eq 2 ] || fail "unknown method should exit 2"
grep -Eq "^gapfill: --methods: unknown method 'nosuch' \(available: ([a-z0-9_]+, )*linear" "$dir/err" || fail "message: $(cat "$dir/err")"
echo "ok"
