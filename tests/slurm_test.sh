#!/usr/bin/env bash
# A campaign run as a Slurm job array of three shards on a single-node Slurm that this test starts
# itself (slurmctld + slurmd on 127.0.0.1, no munge), merged, and compared with the unsharded run.
# Usage: slurm_test.sh CATCHSIM_BINARY
# Exit 77 (CTest: skipped) when Slurm is not installed, unless CATCHSIM_REQUIRE_SLURM=1 (CI).
set -u
bin=$(realpath "$1")
for tool in slurmctld slurmd sbatch sinfo; do
  if ! command -v "$tool" >/dev/null; then
    echo "slurm_test: $tool not found (Debian: apt-get install slurmctld slurmd slurm-client)"
    [[ "${CATCHSIM_REQUIRE_SLURM:-0}" == 1 ]] && exit 1
    exit 77
  fi
done

tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/out/*.log; do
    [[ -f "$log" ]] && { echo "--- $log"; tail -15 "$log"; }
  done
  exit 1
}

# Ports derived from the PID, so that concurrent runs on one machine do not collide.
port=$((20000 + ($$ % 4000) * 2))
node=$(hostname -s)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/out"
cat >"$tmp/slurm.conf" <<EOF
ClusterName=catchsim-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$tmp/slurm.conf

slurmctld -D -i -f "$SLURM_CONF" >>"$tmp/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >>"$tmp/slurmd.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do
  state=$(sinfo -h -n "$node" -o %t 2>/dev/null)
  [[ "$state" == idle* ]] && break
  sleep 0.5
done
[[ "$state" == idle* ]] || fail "the node did not become idle (state '$state')"

cat >"$tmp/campaign.sh" <<EOF
#!/bin/sh
#SBATCH --array=0-2
#SBATCH --output=$tmp/out/shard-%a.log
exec "$bin" campaign --throws 12 --planner ds --jobs 1 --progress none --shard auto/3 --out "$tmp/out/shard-\$SLURM_ARRAY_TASK_ID"
EOF
timeout 600 sbatch --wait --quiet "$tmp/campaign.sh" || fail "sbatch --wait failed (exit $?)"

"$bin" merge --out "$tmp/merged" "$tmp"/out/shard-0 "$tmp"/out/shard-1 "$tmp"/out/shard-2 >/dev/null ||
  fail "catchsim merge of the Slurm shards failed"
"$bin" campaign --throws 12 --planner ds --jobs 1 --progress none --out "$tmp/whole" >/dev/null ||
  fail "the unsharded campaign failed"
source "$(dirname "$0")/results_lib.sh"
[[ "$(strip_measured "$tmp/merged/results.jsonl")" == "$(strip_measured "$tmp/whole/results.jsonl")" ]] ||
  fail "the merged Slurm shards differ from the unsharded run"
echo "slurm: 3 array tasks on a single-node Slurm ($(sinfo -V)), merged: identical to the unsharded run"
