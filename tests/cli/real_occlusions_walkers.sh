#!/usr/bin/env bash
# The real-occlusion benchmark on complete trials that are not in the shared data: every shared recording's natural
# occlusions moved onto three generated walkers (tools/bench-real-occlusions --no-shared-trials --synth 3), every
# method. No fill writes an implausible sample: none farther from the truth than 10 % of the diagonal of the truth's
# box, none non-finite. $1: gapfill (gapfill-synth beside it), $2: shared data folder. Exits 77 (skip) when the
# shared data is absent: the occlusions are the recordings'. Under the sanitizers (ASAN_OPTIONS set, as the asan
# test preset sets it) only bts_dynamic's occlusions are moved: the whole sweep takes about 7 minutes there against
# half a minute natively, and the natively built run has judged every recording already.
set -u
gapfill="$1"
data="$2"
[ -d "$data/formats" ] || { echo "SKIPPED: $data/formats not found (bare clone)"; exit 77; }
root="$(cd "$(dirname "$0")/../.." && pwd)"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
subset=()
[ -n "${ASAN_OPTIONS:-}" ] && subset=(--recordings bts_dynamic)
GAPFILL_DATA="$data" "$root/tools/bench-real-occlusions" --gapfill "$gapfill" --no-shared-trials --synth 3 \
  "${subset[@]}" --out "$dir" >"$dir/log" 2>&1 || fail "bench-real-occlusions exited $?: $(tail -5 "$dir/log")"
json="$dir/occlusions.json"
[ -f "$json" ] || fail "no occlusions.json: $(tail -5 "$dir/log")"
for m in gomes2021 gomes2021_rigid linear spline pattern rigid pca auto; do
  runs=$(grep -c "\"method\": \"$m\"" "$json")
  [ "$runs" -ge 3 ] || fail "$m: $runs runs, expected every recording's occlusions on each of the three walkers"
done
bad=$(grep '"implausible": [1-9]' "$json" | sed -E 's/.*"recording": "([^"]*)", "trial": "([^"]*)".*"method": "([^"]*)".*"implausible": ([0-9]+).*/\3 on \1 over \2: \4/')
[ -z "$bad" ] || fail "implausible samples written: $bad"
echo "ok: $(grep -c '"method"' "$json") fills, none implausible"
