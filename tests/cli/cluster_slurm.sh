#!/usr/bin/env bash
# tools/cluster/gapfill-array.sbatch on a real Slurm: starts a single-node cluster from Debian's packages (munged,
# slurmctld and slurmd on this machine, loopback only, in a temporary folder, stopped on exit whatever happens),
# submits the job array over a folder of generated trials, merges the shards' manifests, and checks every output
# byte for byte, and the manifest row for row, against one batch on this machine. Skips (77) with the reason where
# Slurm is not installed or cannot start. Args: $1 gapfill binary.
set -u
source "$(dirname "$0")/lib/walker.sh"
cluster="$(cd "$(dirname "$0")/../../tools/cluster" && pwd)"
skip() { echo "SKIPPED: $*"; exit 77; }
for p in munged slurmctld slurmd sbatch scontrol; do
  command -v "$p" >/dev/null || [ -x "/usr/sbin/$p" ] || skip "$p not found (tools/lib/deps.sh installs slurm-wlm and munge)"
done
export PATH="$PATH:/usr/sbin"
[ "$(id -u)" -eq 0 ] || skip "a private slurmd must run as root to start jobs; this test runs as $(id -un)"

pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null
  done
  rm -rf "$dir"
}
trap stop EXIT
free_port() {  # an unused loopback port
  local p
  while p=$(shuf -i 20000-60000 -n 1); ss -ltnH 2>/dev/null | awk '{print $4}' | grep -q ":$p$"; do :; done
  echo "$p"
}

s="$dir/slurm"
mkdir -p "$s/state" "$s/spool" "$s/munge"
chmod 700 "$s/munge"
dd if=/dev/urandom of="$s/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$s/munge/munge.key"
munged --force --socket="$s/munge/socket" --key-file="$s/munge/munge.key" --pid-file="$s/munge/pid" \
  --log-file="$s/munge/log" --seed-file="$s/munge/seed" >/dev/null 2>&1 || skip "munged did not start: $(cat "$s/munge/log" 2>/dev/null)"
for _ in $(seq 1 50); do [ -s "$s/munge/pid" ] && break; sleep 0.1; done
[ -s "$s/munge/pid" ] && pids+=("$(cat "$s/munge/pid")") || skip "munged did not start: $(cat "$s/munge/log" 2>/dev/null)"

host=$(hostname -s)
cpus=$(nproc)
cat >"$s/slurm.conf" <<CONF
ClusterName=gapfilltest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
CommunicationParameters=NoInAddrAny,NoCtldInAddrAny
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$s/munge/socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$s/slurm.conf"
slurmctld -D -i >/dev/null 2>&1 &
pids+=($!)
slurmd -D >/dev/null 2>&1 &
pids+=($!)
up=""
for _ in $(seq 1 100); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  [ "$state" = idle ] && { up=1; break; }
  sleep 0.2
done
[ -n "$up" ] || skip "the single-node Slurm did not come up (node state '${state:-none}'): $(tail -3 "$s/slurmctld.log" "$s/slurmd.log" 2>/dev/null | tr '\n' ' ')"
# Loopback only: nothing we started listens on another address.
if command -v ss >/dev/null; then
  for p in "${pids[@]}"; do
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

(cd "$dir/one" && find . -type f ! -name gapfill-manifest.jsonl | sort) >"$dir/one.list"
(cd "$dir/array" && find . -type f ! -name gapfill-manifest.jsonl ! -path './manifests/*' | sort) >"$dir/array.list"
[ "$(wc -l <"$dir/one.list")" -eq 7 ] || fail "the single-machine batch wrote $(wc -l <"$dir/one.list") files"
diff "$dir/one.list" "$dir/array.list" >/dev/null || fail "the array wrote other files: $(diff "$dir/one.list" "$dir/array.list")"
while read -r f; do cmp -s "$dir/one/$f" "$dir/array/$f" || fail "$f differs between the array and one batch"; done <"$dir/one.list"
strip() { sed -E 's/"seconds": [0-9.]+/"seconds": _/' "$1" | LC_ALL=C sort; }
[ "$(strip "$dir/one/gapfill-manifest.jsonl")" = "$(strip "$dir/array/gapfill-manifest.jsonl")" ] ||
  fail "the merged manifest differs from one batch's"
echo "cluster slurm: all checks passed (job $job, 3 tasks, 7 files)"
