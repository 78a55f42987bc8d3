#!/usr/bin/env bash
# tools/cluster/gapfill-array.sbatch on a real Slurm: starts a single-node cluster from Debian's packages
# (tools/cluster/local-slurm: munged, slurmctld and slurmd on this machine, loopback only, in a temporary folder,
# stopped on exit whatever happens),
# submits the job array over a folder of generated trials, merges the shards' manifests, and checks every output
# byte for byte, and the manifest row for row, against one batch on this machine. Skips (77) with the reason where
# Slurm is not installed or cannot start. Args: $1 gapfill binary.
set -u
source "$(dirname "$0")/lib/walker.sh"
source "$(dirname "$0")/lib/same_batch.sh"
cluster="$(cd "$(dirname "$0")/../../tools/cluster" && pwd)"
s="$dir/slurm"
trap '"$cluster/local-slurm" stop "$s"; rm -rf "$dir"' EXIT
env=$("$cluster/local-slurm" start "$s" 2>"$dir/why")
case $? in
  0) eval "$env" ;;
  77) echo "SKIPPED: $(cat "$dir/why")"; exit 77 ;;
  *) fail "local-slurm start: $(cat "$dir/why")" ;;
esac
# Loopback only: nothing we started listens on another address.
if command -v ss >/dev/null; then
  for p in $(cat "$s/pids"); do
    ss -ltnpH 2>/dev/null | grep -F "pid=$p," | awk '{print $4}' | grep -vE '^(127\.0\.0\.1|\[::1\]):' &&
      fail "process $p listens beyond loopback"
  done
fi

# A folder of generated trials, in subfolders and three formats.
mkdir -p "$dir/in/s1" "$dir/in/s2"
for k in 1 2 3 4 5 6 7; do
  case $k in 1|4|7) ext=c3d ;; 2|5) ext=trc ;; *) ext=csv ;; esac
  "$synth" --frames 600 --seed "$k" --gaps -o "$dir/in/s$((k % 2 + 1))/trial$k.$ext" || fail "gapfill-synth"
done
"$gapfill" fill "$dir/in" -o "$dir/one" -j 2 >/dev/null || fail "the single-machine batch exited $?"

job=$(cd "$dir" && GAPFILL="$gapfill" sbatch --parsable --export=ALL --array=0-2 \
  "$cluster/gapfill-array.sbatch" "$dir/in" -o "$dir/array") || fail "sbatch refused the array"
job=${job%%;*}
for _ in $(seq 1 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "the array job $job did not finish in 2 minutes"
"$cluster/merge-manifests" "$dir/array" >/dev/null || fail "merge-manifests exited $?: $(cat "$dir"/gapfill-*.log)"
[ "$(ls "$dir"/array/manifests/shard-*.jsonl | wc -l)" -eq 3 ] || fail "expected 3 shard manifests"

same_batch "$dir/one" "$dir/array" 7 "the array"
echo "cluster slurm: all checks passed (job $job, 3 tasks, 7 files)"
