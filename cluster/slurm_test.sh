#!/usr/bin/env bash
# A real single-node Slurm on this machine (issue 21): munge and slurmctld + slurmd from Debian's
# `munge` and `slurm-wlm` (installed by `bash setup.sh slurm-test`), configured in a temporary
# folder, bound to loopback only (node and controller at localhost / 127.0.0.1,
# CommunicationParameters=NoInAddrAny,NoCtldInAddrAny; the script checks that no Slurm port listens
# beyond loopback). It submits a campaign as a 4-task array job
# (cluster/slurm/campaign.sbatch), merges the shards, runs the same campaign locally, and compares:
# identical per-index results (cluster/compare_reports.py). Needs root (munged and slurmd).
# The daemons it starts are stopped by their PIDs at the end.
#
#   cluster/slurm_test.sh [WALK_SIM] [CAMPAIGN.yaml]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SIM=$(realpath "${1:-$ROOT/build/clients/walk_sim/walk-sim}")
CAMPAIGN=$(realpath "${2:-$ROOT/scenarios/campaigns/slurm_test.yaml}")
[ "$(id -u)" -eq 0 ] || { echo "slurm_test: needs root (munged, slurmd)"; exit 1; }
for p in munged slurmctld slurmd sbatch; do
  command -v "$p" >/dev/null || { echo "slurm_test: '$p' missing: bash setup.sh slurm-test installs munge and slurm-wlm"; exit 1; }
done
WORK=$(mktemp -d /tmp/walk-slurm.XXXXXX)
PIDS=()
cleanup() {
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
  sleep 1
  for pid in "${PIDS[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

# munge: its own key, socket and state under $WORK.
mkdir -p "$WORK/munge" && chmod 700 "$WORK/munge"
dd if=/dev/urandom of="$WORK/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$WORK/munge/munge.key"
MUNGE_SOCKET="$WORK/munge/munge.socket"
munged --force --key-file="$WORK/munge/munge.key" --socket="$MUNGE_SOCKET" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" --seed-file="$WORK/munge/munged.seed"
for _ in $(seq 50); do [ -s "$WORK/munge/munged.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/munge/munged.pid")")

CPUS=$(nproc)
mkdir -p "$WORK/state" "$WORK/spool" "$WORK/log" "$WORK/out"
cat > "$WORK/slurm.conf" <<CONF
ClusterName=walktest
SlurmctldHost=localhost(127.0.0.1)
CommunicationParameters=NoInAddrAny,NoCtldInAddrAny
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
MpiDefault=none
ReturnToService=2
NodeName=localhost NodeHostname=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=1024 State=UNKNOWN
PartitionName=walk Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$WORK/slurm.conf"
slurmctld -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$WORK/slurmctld.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/slurmctld.pid")")
slurmd -f "$SLURM_CONF" -N localhost
for _ in $(seq 50); do [ -s "$WORK/slurmd.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/slurmd.pid")")
for _ in $(seq 100); do sinfo -h -o %T 2>/dev/null | grep -qE "idle|mixed" && break; sleep 0.2; done
sinfo
# Loopback only: every socket the daemons listen on is bound to 127.0.0.1.
for pid in "${PIDS[@]:1}"; do
  if ss -ltnpH 2>/dev/null | grep "pid=$pid," | awk '{print $4}' | grep -v '^127\.0\.0\.1:' | grep -q .; then
    ss -ltnp | grep "pid=$pid,"
    echo "slurm_test: a Slurm daemon (pid $pid) listens beyond loopback"; exit 1
  fi
done

# The array job: 4 shards at low priority (nice), then the merge.
JOB=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --mem-per-cpu=256M --chdir="$WORK/out" \
  --export=ALL,CAMPAIGN="$CAMPAIGN",OUT="$WORK/out/shards",WALK_SIM="$SIM" --nice=15 \
  "$ROOT/cluster/slurm/campaign.sbatch")
echo "submitted array job $JOB"
for _ in $(seq 3600); do
  [ -z "$(squeue -h -j "$JOB" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$JOB")" ] || { echo "slurm_test: job $JOB still running after an hour"; exit 1; }
ls "$WORK/out/shards"
"$SIM" campaign-merge "$WORK/out/shards" --out "$WORK/out/merged" || true
nice -n 15 "$SIM" campaign "$CAMPAIGN" --jobs 2 --out "$WORK/out/local" || true
python3 "$ROOT/cluster/compare_reports.py" "$WORK/out/merged/report.json" "$WORK/out/local/report.json"
n=$(ls "$WORK/out/shards"/shard-*-of-4.json | wc -l)
[ "$n" -eq 4 ] || { echo "slurm_test: $n shard reports, not 4"; exit 1; }
echo "slurm test: OK (4 Slurm array tasks, merged = local; work folder $WORK)"
