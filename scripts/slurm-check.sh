#!/usr/bin/env bash
# Runs the README's two `sbatch` lines (section "Large runs: sharding") on a one-node Slurm cluster
# started here on localhost, for one table on the small built-in benchmark with 4 shards, and checks
# that the assembled table equals an unsharded run byte for byte and that every descriptor was
# extracted exactly once. Not part of .ci/run.
#
#   scripts/slurm-check.sh [--keep]      (as root; needs scripts/build.sh to have run)
#
# Installs slurm-wlm and munge from Debian when missing. munged, slurmctld and slurmd (2 CPUs) run
# in the foreground of this script with their configuration, key, sockets, state and logs in a
# temporary folder and on free ports, so they stay apart from any system Slurm; they are stopped at
# exit by the PIDs this script started. The README lines are read from README.md and run with
# `shards=4 run='--synthetic-size small table tab:fair-vlad'`, the shared cache in $PAPER_REPRO_CACHE.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD

keep=0
for arg in "$@"; do
  case "$arg" in
    --keep) keep=1 ;;
    *) echo "slurm-check: unknown option '$arg' (expected --keep)" >&2; exit 2 ;;
  esac
done
[[ $(id -u) -eq 0 ]] || { echo "slurm-check: needs root (apt-get, munged, slurmd)" >&2; exit 2; }
cli_dir=$repo/build/paper_repro
[[ -x $cli_dir/paper_repro ]] || { echo "slurm-check: $cli_dir/paper_repro not found: run scripts/build.sh first" >&2; exit 2; }
fail() { echo "slurm-check: FAIL: $*" >&2; exit 1; }

# The README's sbatch lines, continuation lines joined, and the variables they use.
readme_sbatch_lines() {
  awk '/^## Large runs: sharding/ { section = 1; next } /^## / { section = 0 }
       section && /^```sh/ { block = 1; next } section && block && /^```/ { exit } block { print }' README.md |
    sed -e ':join' -e '/\\$/N; s/\\\n[[:space:]]*/ /; t join' | grep -E '^sbatch '
}
mapfile -t sbatch_lines < <(readme_sbatch_lines)
[[ ${#sbatch_lines[@]} -eq 2 ]] || fail "README's sharding section has ${#sbatch_lines[@]} sbatch lines, expected 2"

missing=()
for p in slurmctld slurmd slurm-client munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "slurm-check: installing slurm-wlm munge (missing: ${missing[*]})" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q --no-install-recommends slurm-wlm munge > /dev/null ||
    { apt-get update -q > /dev/null && apt-get install -y -q --no-install-recommends slurm-wlm munge > /dev/null; }
fi

tmp=$(mktemp -d /var/tmp/paper_repro-slurm-check.XXXXXX)
chmod 700 "$tmp"
pids=()
cleanup() {
  local pid i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do  # slurmd, slurmctld, then munged
    pid=${pids[i]}
    kill -TERM "$pid" 2> /dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.2; done
    kill -KILL "$pid" 2> /dev/null || true
    wait "$pid" 2> /dev/null || true
  done
  if [[ $keep -eq 1 ]]; then echo "slurm-check: kept $tmp" >&2; else rm -rf "$tmp"; fi
}
trap cleanup EXIT

free_port() {  # a TCP port nobody listens on, from a range away from Slurm's defaults
  local port
  for port in $(shuf -i 20000-29999 -n 50); do
    ss -Htln "sport = :$port" | grep -q . || { echo "$port"; return; }
  done
  fail "no free TCP port found"
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
[[ $slurmd_port != "$ctld_port" ]] || slurmd_port=$((ctld_port + 1))

# munge: a fresh key and socket of our own.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/work"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --foreground --force --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" \
  > /dev/null 2>&1 &
pids+=($!)

cat > "$tmp/slurm.conf" << EOF
# One node on localhost for scripts/slurm-check.sh (written at $(date -u +%FT%TZ)).
ClusterName=paperreprocheck
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=86400
NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=check Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf

for _ in $(seq 50); do [[ -S $tmp/munge/munge.socket ]] && break; sleep 0.2; done
[[ -S $tmp/munge/munge.socket ]] || fail "munged did not start: $(cat "$tmp/munge/munged.log" 2> /dev/null)"
slurmctld -D -i > "$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -N localhost > "$tmp/slurmd.out" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 120); do
  state=$(sinfo -h -n localhost -o %T 2> /dev/null || true)
  [[ $state == idle ]] && break
  sleep 0.5
done
[[ $state == idle ]] || fail "node not idle after 60 s (state '${state}'): $(tail -5 "$tmp/slurmctld.log" "$tmp/slurmd.log" 2>&1)"
echo "slurm-check: cluster up (slurmctld :$ctld_port, slurmd :$slurmd_port, $(sinfo -h -o '%c CPUs'))" >&2

# The README's lines, as a user submits them: paper_repro on PATH, one shared cache, from the
# folder the outputs go to.
export PATH=$cli_dir:$PATH
export PAPER_REPRO_CACHE=$tmp/work/cache
shards=4
run='--synthetic-size small table tab:fair-vlad'
cd "$tmp/work"
start=$(date +%s.%N)
job_ids=()
for line in "${sbatch_lines[@]}"; do
  echo "slurm-check: \$ $line" >&2
  out=$(eval "$line")
  echo "slurm-check: $out" >&2
  [[ $out =~ ^Submitted\ batch\ job\ ([0-9]+)$ ]] || fail "sbatch said '$out'"
  job_ids+=("${BASH_REMATCH[1]}")
done
for _ in $(seq 7200); do
  [[ -z $(squeue -h -o %i) ]] && break
  sleep 1
done
end=$(date +%s.%N)
[[ -z $(squeue -h -o %i) ]] || fail "jobs still queued after 2 h: $(squeue)"
wall=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
for id in "${job_ids[@]}"; do
  scontrol -o show job "$id" | while read -r record; do
    [[ $record == *"JobState=COMPLETED"* && $record == *"ExitCode=0:0"* ]] ||
      fail "job $id: $(grep -o 'JobId=[^ ]*\|JobState=[^ ]*\|ExitCode=[^ ]*' <<< "$record" | tr '\n' ' ')"
  done
done
echo "slurm-check: $shards shard jobs and the assembling job completed in $wall s (submission to last job done)" >&2

# The unsharded run of the same table, on its own cache.
mkdir -p "$tmp/reference"
(cd "$tmp/reference" && paper_repro --quiet --cache-dir "$tmp/reference/cache" ${run})
table=results/tables/tab_fair_vlad.tex
cmp "$tmp/work/$table" "$tmp/reference/$table" || fail "the assembled $table differs from the unsharded run's"
echo "slurm-check: assembled $table equals the unsharded run's byte for byte ($(wc -c < "$table") bytes)" >&2

# Every descriptor extracted once: the shards' extraction counts add up to the unsharded run's
# descriptor entries, the shared cache holds exactly those, and the assembling run computed none.
count_descriptors() { find "$1"/entries -path '*/entries/descriptor-*' -type f -name '*.bin' | wc -l; }
reference_descriptors=$(count_descriptors "$tmp/reference/cache")
shared_descriptors=$(count_descriptors "$tmp/work/cache")
extracted=0
for ((i = 0; i < shards; i++)); do
  log=$tmp/work/slurm-${job_ids[0]}_$i.out
  done_line=$(grep -o "shard $i/$shards: done, [0-9]*" "$log") || fail "$log has no 'shard $i/$shards: done' line"
  echo "slurm-check: ${done_line}" >&2
  extracted=$((extracted + ${done_line##* }))
done
assembled_computed=$(/usr/bin/python3 -c '
import json, sys
record = json.load(open(sys.argv[1]))
print(sum(s.get("computed", 0) for k, s in record["cache"].items() if k.startswith("descriptor-")))' \
  "$tmp/work/results/tables/tab_fair_vlad.json")
echo "slurm-check: descriptors: shards extracted $extracted, shared cache holds $shared_descriptors," \
  "unsharded run has $reference_descriptors, assembling run computed $assembled_computed" >&2
[[ $reference_descriptors -gt 0 ]] || fail "the unsharded run cached no descriptor"
[[ $extracted -eq $reference_descriptors ]] || fail "shards extracted $extracted descriptors, expected $reference_descriptors"
[[ $shared_descriptors -eq $reference_descriptors ]] || fail "shared cache holds $shared_descriptors descriptors, expected $reference_descriptors"
[[ $assembled_computed -eq 0 ]] || fail "the assembling run computed $assembled_computed descriptors"
echo "slurm-check: ok (Slurm wall time $wall s)"
