#!/usr/bin/env bash
# A Slurm job array over one batch: each task fills one shard of the input list with the same CLI
# (gapfill fill --shard K/N), into the same OUTDIR, with its own manifest; merge-manifests joins them afterwards.
#
#   id=$(sbatch --parsable --array=0-15 tools/cluster/gapfill-array.sbatch IN... -o OUTDIR [fill options])
#   sbatch --dependency=afterany:$id --wrap "tools/cluster/merge-manifests OUTDIR"
#
# IN and OUTDIR must be on a file system every node sees (the cluster's shared home or scratch), and `gapfill` on
# PATH there (or GAPFILL=/path/to/gapfill exported with sbatch --export). The task's share of the list is fixed
# by the sorted list itself, so tasks never fill the same file and a resubmitted array skips what is done.
#SBATCH --job-name=gapfill
#SBATCH --cpus-per-task=1
#SBATCH --output=gapfill-%A_%a.log
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=...}"
gapfill=${GAPFILL:-gapfill}
outdir=""
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[i]}" in
    -o | --output) outdir=${args[i + 1]:-} ;;
    -o=* | --output=*) outdir=${args[i]#*=} ;;
  esac
done
[ -n "$outdir" ] || { echo "gapfill-array.sbatch: give -o OUTDIR" >&2; exit 2; }
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
n=${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=...}
mkdir -p "$outdir/manifests"
exec "$gapfill" fill "$@" -j "${SLURM_CPUS_PER_TASK:-1}" --shard "$k/$n" --manifest "$outdir/manifests/shard-$k.jsonl"
