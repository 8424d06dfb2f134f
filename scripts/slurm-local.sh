#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the design-study integration test
# (scripts/test-study-slurm.sh, run by .ci/run) and for trying `fivebar study slurm` by hand.
#
#   scripts/slurm-local.sh start DIR   # installs slurm-wlm and munge if missing (Debian, root),
#                                      # writes DIR/slurm.conf, starts munged, slurmctld, slurmd,
#                                      # waits until the node is idle; prints `export SLURM_CONF=…`
#   scripts/slurm-local.sh stop DIR    # stops them by their pid files
#
# Everything lives under DIR (configuration, state, spool, logs, pid files) except munge's
# socket, which Slurm's munge plugins look for at /run/munge. Root is required (SlurmUser=root;
# munged runs as the munge user with a fresh key). A failure says why and exits non-zero: the
# test that needs the cluster fails with that reason, it is not skipped.
set -euo pipefail

cmd=${1:-}; dir=${2:-}
if [ -z "$cmd" ] || [ -z "$dir" ]; then
  echo "usage: $0 start|stop DIR" >&2; exit 2
fi
mkdir -p "$dir"; dir=$(cd "$dir" && pwd)

stop() {
  for name in slurmd slurmctld; do
    if [ -f "$dir/$name.pid" ]; then kill "$(cat "$dir/$name.pid")" 2>/dev/null || true; fi
  done
  if [ -f "$dir/munge/munged.pid" ]; then kill "$(cat "$dir/munge/munged.pid")" 2>/dev/null || true; fi
  sleep 1
  rm -f "$dir"/slurmd.pid "$dir"/slurmctld.pid "$dir"/munge/munged.pid
}

fail() {
  echo "slurm-local: $*" >&2
  for log in "$dir"/slurmctld.log "$dir"/slurmd.log "$dir"/munge/munged.log; do
    [ -f "$log" ] && { echo "--- $log (last lines)" >&2; tail -n 15 "$log" >&2; }
  done
  stop
  exit 1
}

case "$cmd" in
  stop) stop; echo "slurm-local: stopped"; exit 0 ;;
  start) ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac

[ "$(id -u)" -eq 0 ] || { echo "slurm-local: must run as root (SlurmUser=root, munged as munge)" >&2; exit 1; }
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  echo "slurm-local: installing slurm-wlm and munge (Debian)"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null \
    || { echo "slurm-local: apt-get install slurm-wlm munge failed" >&2; exit 1; }
fi
stop

host=$(hostname -s)
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))

# munge: a fresh key, everything owned by munge and closed to others (munged checks); the munge
# user must be able to reach DIR (mktemp -d makes 0700 folders: chmod 0755 them).
runuser -u munge -- test -x "$dir" \
  || { echo "slurm-local: the munge user cannot enter $dir (every folder above it needs o+x)" >&2; exit 1; }
mkdir -p "$dir/munge" /run/munge
chown munge:munge "$dir/munge" /run/munge
chmod 0700 "$dir/munge"; chmod 0755 /run/munge
rm -f "$dir/munge/munge.key"
mungekey --create --keyfile="$dir/munge/munge.key" --force >/dev/null
chown munge:munge "$dir/munge/munge.key"; chmod 0400 "$dir/munge/munge.key"
runuser -u munge -- munged --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed" --socket=/run/munge/munge.socket.2 --force \
  || fail "munged did not start"
for _ in $(seq 50); do [ -S /run/munge/munge.socket.2 ] && break; sleep 0.1; done
munge -n </dev/null | unmunge >/dev/null || fail "munge round trip failed"

mkdir -p "$dir/state" "$dir/spool"
cat > "$dir/slurm.conf" <<CONF
# Written by scripts/slurm-local.sh: one node, everything under $dir.
ClusterName=fivebar-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
NodeName=$host CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -c -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 60); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n1 || true)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "${state:-}" = idle ] || fail "the node is not idle after 30 s (sinfo: '${state:-nothing}')"
echo "export SLURM_CONF=$SLURM_CONF" > "$dir/env"
echo "slurm-local: node $host ($cpus CPUs) idle; export SLURM_CONF=$SLURM_CONF"
