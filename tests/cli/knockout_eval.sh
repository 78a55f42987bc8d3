#!/usr/bin/env bash
# gapfill knockout and eval end to end on a generated walker: masks, determinism, scores, exact error messages.
# $1: the gapfill binary, $2: the shared data folder (unused).
set -u
source "$(dirname "$0")/lib/walker.sh"
walk=$(walker 1500 3) || exit 1
ext=csv

"$gapfill" knockout "$walk" -o "$dir/gapped.$ext" --length 120 --markers 4 --where middle --seed 9 \
  --mask "$dir/m.json" >"$dir/out" || fail "knockout exited $?"
grep -q "^removed 960 samples of 4 markers" "$dir/out" || fail "knockout said: $(cat "$dir/out")"
grep -q '"format": "gapfill-knockout-mask"' "$dir/m.json" || fail "mask file"
"$gapfill" knockout "$walk" -o "$dir/again.$ext" --length 120 --markers 4 --seed 9 --mask "$dir/m2.json" >/dev/null
cmp -s "$dir/m.json" "$dir/m2.json" || fail "the same seed gave a different mask"
"$gapfill" knockout "$walk" -o "$dir/other.$ext" --length 120 --markers 4 --seed 10 --mask "$dir/m3.json" >/dev/null
cmp -s "$dir/m.json" "$dir/m3.json" && fail "another seed gave the same mask"

# The truth scored against itself is perfect; the gapped trial (nothing filled) is penalised on every sample.
"$gapfill" eval --truth "$walk" --filled "$walk" --mask "$dir/m.json" --json >"$dir/e1" || fail "eval exited $?"
grep -q '"rmse_marker_mm": 0, "rmse_pose_mm": 0' "$dir/e1" || fail "self-score: $(cat "$dir/e1")"
"$gapfill" eval --truth "$walk" --filled "$dir/gapped.$ext" --mask "$dir/m.json" --json >"$dir/e2"
grep -q '"samples": 960, "frames": 240, "unfilled_samples": 960' "$dir/e2" || fail "gapped score: $(cat "$dir/e2")"
grep -q '"penalty_from_bounding_box": true' "$dir/e2" || fail "penalty: $(cat "$dir/e2")"
"$gapfill" eval --truth "$walk" --filled "$walk" --mask "$dir/m.json" | grep -q "^rmse per marker: 0.000 mm" \
  || fail "text output"

# Errors: exact messages and exit statuses.
"$gapfill" knockout "$walk" -o "$dir/x.$ext" --length 60 --markers 1 --where sideways --mask "$dir/x.json" 2>"$dir/err"
[ $? -eq 2 ] || fail "--where sideways should exit 2"
grep -qx "gapfill: --where: 'sideways' is not middle or edge" "$dir/err" || fail "message: $(cat "$dir/err")"
"$gapfill" knockout "$walk" -o "$dir/x.$ext" --length 800 --markers 1 --mask "$dir/x.json" 2>"$dir/err"
[ $? -eq 2 ] || fail "a gap too long should exit 2"
grep -qx "gapfill: $walk: knockout (middle, 800 frames, 1 markers): the trial has 1500 frames; this needs at least 1603 (two gaps, one frame between them and one at each end)" "$dir/err" \
  || fail "message: $(cat "$dir/err")"
head -c 100 "$dir/m.json" >"$dir/broken.json"
"$gapfill" eval --truth "$walk" --filled "$walk" --mask "$dir/broken.json" 2>"$dir/err"
[ $? -eq 3 ] || fail "a truncated mask should exit 3"
grep -q "^gapfill: $dir/broken.json: mask JSON: syntax error while parsing .* (at byte 100)$" "$dir/err" || fail "message: $(cat "$dir/err")"
sed 's/"removed": \[/"removed": [{"marker": 0, "first": 5, "last": 99999},/' "$dir/m.json" >"$dir/outside.json"
"$gapfill" eval --truth "$walk" --filled "$walk" --mask "$dir/outside.json" 2>"$dir/err"
[ $? -eq 3 ] || fail "a mask with a run outside the trial should exit 3"
grep -qx "gapfill: $dir/outside.json: mask JSON: removed\[0\]: run 5-99999 is not within 1500 frames" "$dir/err" \
  || fail "message: $(cat "$dir/err")"
"$synth" --frames 1400 --seed 3 -o "$dir/short.$ext" || fail "synth"
"$gapfill" eval --truth "$dir/short.$ext" --filled "$walk" --mask "$dir/m.json" 2>"$dir/err"
[ $? -eq 3 ] || fail "a mask of another trial should exit 3"
grep -q "the mask is for 1500 frames, the trial has 1400" "$dir/err" || fail "message: $(cat "$dir/err")"
echo "ok"
