#!/usr/bin/env bash
# Starts a one-node Slurm cluster in a temporary folder (munged, slurmctld and slurmd with a
# generated slurm.conf; root only, as on the CI machines), runs "$@" with SLURM_CONF pointing at
# it, and stops the daemons it started, by their process ids, however the command ends.
set -euo pipefail
[[ $(id -u) -eq 0 ]] || { echo "one_node_slurm: needs root (slurmd runs the tasks as root)" >&2; exit 77; }
for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || { echo "one_node_slurm: $tool is missing (scripts/setup-deps.sh installs slurm-wlm and munge)" >&2; exit 1; }
done

dir=$(mktemp -d /tmp/threefold-slurm.XXXXXX)
pids=()
stop() {
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid"; do
    [[ -s $pidfile ]] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  sleep 1
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munged.pid"; do
    [[ -s $pidfile ]] && kill -9 "$(cat "$pidfile")" 2>/dev/null || true
  done
  rm -rf "$dir"
}
trap stop EXIT

host=$(hostname -s)
cpus=$(nproc)
# Ports of our own, so a cluster of the machine (if any) is never touched.
ctld_port=$((20000 + RANDOM % 20000))
mkdir -p "$dir/state" "$dir/spool"
mungekey --create --keyfile="$dir/munge.key" --force >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$dir/munge.key" bs=1 count=1024 status=none
chmod 600 "$dir/munge.key"
munged --force --key-file="$dir/munge.key" --socket="$dir/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge.seed"

cat >"$dir/slurm.conf" <<CONF
ClusterName=threefold-test
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [[ $state == idle* ]] && break
  sleep 0.5
done
if [[ $(sinfo -h -o %T 2>/dev/null || true) != idle* ]]; then
  echo "one_node_slurm: the node did not come up; slurmctld.log and slurmd.log:" >&2
  tail -20 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
  exit 1
fi
"$@"
