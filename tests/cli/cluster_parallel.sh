#!/usr/bin/env bash
# tools/cluster/parallel-fill, the GNU parallel recipe, run for real against this machine (--sshlogin ":", the
# local login; other machines differ only in being reached over SSH): its outputs are byte for byte, and its
# merged manifest row for row, those of one batch on this machine, and a file it could not fill makes it exit 5.
# Skips (77) where GNU parallel is not installed. Args: $1 gapfill binary.
set -u
source "$(dirname "$0")/lib/walker.sh"
source "$(dirname "$0")/lib/same_batch.sh"
cluster="$(cd "$(dirname "$0")/../../tools/cluster" && pwd)"
command -v parallel >/dev/null || { echo "SKIPPED: GNU parallel not found (tools/lib/deps.sh installs it)"; exit 77; }
mkdir -p "$dir/in/a" "$dir/in/b"
for k in 1 2 3 4 5; do
  case $k in 1|3) ext=c3d ;; 2) ext=trc ;; *) ext=csv ;; esac
  "$synth" --frames 500 --seed "$k" --gaps -o "$dir/in/$([ $k -le 2 ] && echo a || echo b)/trial$k.$ext" || fail "gapfill-synth"
done
"$gapfill" fill "$dir/in" -o "$dir/one" >/dev/null || fail "the single-machine batch exited $?"
GAPFILL="$gapfill" "$cluster/parallel-fill" "2/:" 3 "$dir/in" -o "$dir/par" >"$dir/log" 2>&1 ||
  fail "parallel-fill exited $?: $(cat "$dir/log")"
[ "$(ls "$dir"/par/manifests/shard-*.jsonl | wc -l)" -eq 3 ] || fail "expected 3 shard manifests"
same_batch "$dir/one" "$dir/par" 5 "parallel-fill"
# A corrupt file: its shard exits 5, the others go on, and the merged run says so.
printf 'not a trial\n' >"$dir/in/b/broken.c3d"
GAPFILL="$gapfill" "$cluster/parallel-fill" ":" 3 "$dir/in" -o "$dir/par" >"$dir/log" 2>&1
rc=$?
[ "$rc" -eq 5 ] || fail "parallel-fill with a corrupt file exited $rc, expected 5: $(cat "$dir/log")"
grep -qF '{"file": "b/broken.c3d", "status": "failed"' "$dir/par/gapfill-manifest.jsonl" || fail "no failed row for broken.c3d"
[ "$(grep -c '"status": "skipped"' "$dir/par/gapfill-manifest.jsonl")" -eq 5 ] || fail "the filled files were not skipped"
echo "cluster parallel: all checks passed"
