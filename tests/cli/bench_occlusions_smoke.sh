#!/usr/bin/env bash
# gapfill bench --masks-from on generated walkers: the occlusions of a walker with realistic gaps moved onto a
# complete walker, two methods. The tables' shape, the JSON runs, the seed reproducing the moves, and clear errors
# for bad arguments. Seconds, not minutes. $1: gapfill, $2: shared data folder (unused).
set -u
source "$(dirname "$0")/lib/walker.sh"
walk=$(walker 600 2) || exit 1
rec="$dir/rec.csv"
"$synth" --frames 400 --seed 3 --gaps -o "$rec" 2>"$dir/synth.err" || fail "gapfill-synth --gaps: $(cat "$dir/synth.err")"

run() { "$gapfill" bench --masks-from "$rec" "$walk" --methods linear,spline --seed 9 "$@"; }
run --json "$dir/a.json" >"$dir/out" 2>"$dir/err" || fail "bench exited $?: $(cat "$dir/err")"
cat "$dir/out"
grep -q "^gapfill bench --masks-from: 1 recordings x 1 complete trials x 1 moves, 2 methods, seed 9; errors in mm" \
  "$dir/out" || fail "header"
grep -q "^Real occlusions per method" "$dir/out" || fail "no per-method table"
grep -q "^Real occlusions per recording x complete trial x method" "$dir/out" || fail "no per-pair table"
# Method, fills, RMSE, coverage, coverage >= 3, of fillable, implausible, worst, mean s, max s.
grep -Eq "^linear +1 +[0-9]+\.[0-9] +[0-9]+\.[0-9] +[0-9]+\.[0-9] +[0-9]+\.[0-9] +0 +[0-9]+\.[0-9] +[0-9.]+ +[0-9.]+$" \
  "$dir/out" \
  || fail "linear's row"
grep -Eq "^rec\.csv +walk-600-2\.csv +spline +1 " "$dir/out" || fail "per-pair row"
grep -Eiq "nan|inf" "$dir/out" && fail "non-finite numbers"
[ "$(grep -c '"recording": "rec.csv", "trial": "walk-600-2.csv"' "$dir/a.json")" -eq 2 ] || fail "JSON runs"
counts='"removed": [1-9][0-9]*, "filled": [0-9]+, "removed_supported": [0-9]+, "filled_supported": [0-9]+, '
counts+='"removed_fillable": [0-9]+, "filled_fillable": [0-9]+'
grep -Eq "$counts" "$dir/a.json" || fail "JSON counts"

# The seed reproduces the move (all but the timings); another seed moves the pattern elsewhere.
run --json "$dir/b.json" >/dev/null 2>&1 || fail "second run"
strip() { sed -E 's/"seconds": [0-9.e+-]+//' "$1"; }
[ "$(strip "$dir/a.json")" = "$(strip "$dir/b.json")" ] || fail "the same seed gave other runs"
"$gapfill" bench --masks-from "$rec" "$walk" --methods linear --seed 10 --json "$dir/c.json" >/dev/null 2>&1 \
  || fail "seed 10"
[ "$(grep -o '"offset": [0-9]*' "$dir/a.json" | head -1)" != "$(grep -o '"offset": [0-9]*' "$dir/c.json")" ] \
  || fail "seeds 9 and 10 gave the same offset"

# Bad arguments: exit 2 (usage) or 3 (input), each with a message that says what is wrong.
expect() {  # status, message, arguments...
  local status="$1" message="$2"
  shift 2
  "$gapfill" bench "$@" >/dev/null 2>"$dir/err"
  local got=$?
  [ "$got" -eq "$status" ] || fail "bench $*: exit $got, expected $status: $(cat "$dir/err")"
  grep -qF -- "$message" "$dir/err" || fail "bench $*: message: $(cat "$dir/err")"
}
expect 2 "gapfill: --lengths does not apply with --masks-from: the recordings' own gaps replace the knockout grid" \
  --masks-from "$rec" "$walk" --lengths 60
expect 2 "gapfill: bench --masks-from needs at least one complete trial FILE" --masks-from "$rec"
expect 2 "gapfill: --methods: unknown method 'nosuch'" --masks-from "$rec" "$walk" --methods nosuch
expect 2 "gapfill: --combos: must be at least 1" --masks-from "$rec" "$walk" --combos 0
expect 3 "gapfill: $rec: not a complete trial: " --masks-from "$rec" "$rec"
expect 3 "gapfill: $walk: the recording has no natural gap: every marker it measures at all is measured in every frame" \
  --masks-from "$walk" "$walk"
expect 3 "gapfill: $dir/none.c3d: cannot open the file" --masks-from "$dir/none.c3d" "$walk"
echo "ok"
