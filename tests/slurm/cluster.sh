#!/bin/sh
# A single-node Slurm cluster on this host for the Slurm backend's tests (tests/test_slurm.c).
#   tests/slurm/cluster.sh start DIR   start munged, slurmctld and slurmd with state in DIR;
#                                      prints SLURM_CONF=DIR/slurm.conf on success
#   tests/slurm/cluster.sh stop DIR    stop the daemons started there, by their pids
#   tests/slurm/cluster.sh stopctld DIR / startctld DIR   stop or start slurmctld alone
# Needs root (the daemons run as root) and Debian's slurm-wlm and munge.
# MaxArraySize is set small (4) so that the tests exercise the splitting of big arrays; the
# daemons talk over 127.0.0.1, so the host name needs no DNS entry.
set -eu
cmd=$1
dir=$2
conf=$dir/slurm.conf
host=$(hostname -s)

wait_for() { # wait_for SECONDS COMMAND...: retry the command until it succeeds
  n=$1; shift
  while ! "$@" >/dev/null 2>&1; do
    n=$((n - 1))
    [ "$n" -gt 0 ] || return 1
    sleep 1
  done
}

stop_pid() {
  f=$1
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  kill "$pid" 2>/dev/null || true
  i=0
  while kill -0 "$pid" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
  kill -9 "$pid" 2>/dev/null || true
  rm -f "$f"
}

start_ctld() {
  slurmctld -f "$conf" -L "$dir/slurmctld.log"
  SLURM_CONF=$conf wait_for 30 scontrol ping || { echo "slurmctld did not come up: $dir/slurmctld.log" >&2; exit 1; }
  SLURM_CONF=$conf scontrol ping | grep -q UP || { echo "slurmctld did not come up: $dir/slurmctld.log" >&2; exit 1; }
}

case $cmd in
start)
  [ "$(id -u)" = 0 ] || { echo "cluster.sh: needs root" >&2; exit 77; }
  for p in munged slurmctld slurmd; do
    command -v $p >/dev/null || { echo "cluster.sh: $p missing (apt-get install slurm-wlm munge)" >&2; exit 77; }
  done
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool"
  chmod 700 "$dir/munge"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 2>/dev/null
  chmod 400 "$dir/munge/munge.key"
  munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/seed"
  cpus=$(nproc)
  cat >"$conf" <<CONF
ClusterName=jetsweep-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
ReturnToService=2
MaxArraySize=4
MinJobAge=3600
KillWait=10
SlurmctldTimeout=30
SlurmdTimeout=60
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  start_ctld
  slurmd -f "$conf" -L "$dir/slurmd.log"
  SLURM_CONF=$conf wait_for 30 sh -c "sinfo -h -o %t | grep -q idle" ||
    { echo "slurmd did not come up: $dir/slurmd.log" >&2; exit 1; }
  echo "SLURM_CONF=$conf"
  ;;
stop)
  stop_pid "$dir/slurmd.pid"
  stop_pid "$dir/slurmctld.pid"
  stop_pid "$dir/munged.pid"
  ;;
stopctld) stop_pid "$dir/slurmctld.pid" ;;
startctld) start_ctld ;;
*) echo "usage: cluster.sh start|stop|stopctld|startctld DIR" >&2; exit 2 ;;
esac
