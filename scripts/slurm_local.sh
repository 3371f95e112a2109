#!/usr/bin/env bash
# A single-node Slurm on this machine, from Debian's slurm-wlm and munge (scripts/setup.sh
# installs them): munged, slurmctld and slurmd with their config, keys, spool, state and logs
# in one directory of this script's own, the node's CPUs = nproc. For trying
# `copycat experiment --launcher slurm` on a laptop, and for the tests (as root, as in CI).
#   scripts/slurm_local.sh start    start it (or check that it runs); prints the env line
#   scripts/slurm_local.sh status   what runs, and sinfo
#   scripts/slurm_local.sh stop     stop every daemon it started; nothing is left running
# Clients need SLURM_CONF: `source "$COPYCAT_SLURM_DIR/env.sh"` (printed by start).
# Environment: COPYCAT_SLURM_DIR (default /tmp/copycat-slurm), COPYCAT_SLURM_PORT (first of
# two TCP ports on 127.0.0.1-reachable host, default 16817).
set -euo pipefail
dir="${COPYCAT_SLURM_DIR:-/tmp/copycat-slurm}"
port="${COPYCAT_SLURM_PORT:-16817}"
conf="$dir/slurm.conf"
host="$(hostname -s)"
export SLURM_CONF="$conf"

fail() {
  echo "slurm_local: $*" >&2
  exit 1
}

pid_alive() { [[ -f "$1" ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

need() {
  for bin in munged slurmctld slurmd sinfo sbatch squeue scancel; do
    command -v "$bin" >/dev/null || [[ -x "/usr/sbin/$bin" ]] ||
      fail "'$bin' is missing: install slurm-wlm and munge (bash scripts/setup.sh --no-build)"
  done
}

write_config() {
  mkdir -p "$dir"/{munge,spool/ctld,spool/d,log,run}
  chmod 700 "$dir/munge"
  if [[ ! -s "$dir/munge/munge.key" ]]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 400 "$dir/munge/munge.key"
  fi
  # The node as slurmd sees it (CPUs, sockets, memory), so that it registers without a mismatch.
  local node
  node="$(/usr/sbin/slurmd -C 2>/dev/null | head -n 1)" || true
  [[ "$node" == NodeName=* ]] || node="NodeName=$host CPUs=$(nproc)"
  node="$(sed -E "s/^NodeName=[^ ]+/NodeName=$host/; s/ UpTime=.*//" <<<"$node")"
  cat >"$conf" <<EOF
# Written by scripts/slurm_local.sh: a single-node cluster for copycat_imitation.
ClusterName=copycat-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
SlurmdTimeout=60
KillWait=5
MinJobAge=60
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  echo "export SLURM_CONF='$conf'" >"$dir/env.sh"
}

start() {
  need
  [[ $(id -u) -eq 0 ]] || fail "slurmd must run as root to start jobs (run as root, as CI does)"
  if pid_alive "$dir/run/slurmctld.pid" && pid_alive "$dir/run/slurmd.pid" && pid_alive "$dir/munge/munged.pid"; then
    echo "slurm_local: already running ($dir)" >&2
  else
    stop >/dev/null 2>&1 || true
    write_config
    /usr/sbin/munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" ||
      fail "munged did not start (log: $dir/munge/munged.log)"
    /usr/sbin/slurmctld -f "$conf" || fail "slurmctld did not start (log: $dir/log/slurmctld.log)"
    /usr/sbin/slurmd -f "$conf" || fail "slurmd did not start (log: $dir/log/slurmd.log)"
  fi
  # Ready when the node is idle (or mixed/allocated by earlier jobs) in sinfo.
  local state=""
  for _ in $(seq 1 120); do
    state="$(sinfo -h -N -o '%T' 2>/dev/null | head -n 1)" || true
    case "$state" in
      idle* | mixed* | allocated*) break ;;
      down* | drain*) scontrol update NodeName="$host" State=RESUME >/dev/null 2>&1 || true ;;
    esac
    sleep 0.5
  done
  case "$state" in
    idle* | mixed* | allocated*) ;;
    *)
      tail -n 5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 2>/dev/null || true
      fail "the node did not become ready (state '${state:-none}'; logs in $dir/log)"
      ;;
  esac
  echo "slurm_local: running, node $host ($(nproc) CPUs), config $conf" >&2
  echo "source '$dir/env.sh'"
}

stop() {
  if [[ -f "$conf" ]] && pid_alive "$dir/run/slurmctld.pid"; then
    scancel --full --quiet --user="$(id -un)" >/dev/null 2>&1 || true
  fi
  local pidfile pid
  for pidfile in "$dir/run/slurmd.pid" "$dir/run/slurmctld.pid" "$dir/munge/munged.pid"; do
    [[ -f "$pidfile" ]] || continue
    pid="$(cat "$pidfile")"
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$pidfile"
  done
  # Job steps slurmd started (slurmstepd) die with their jobs; make sure none is left.
  pkill -f "slurmstepd.*$dir" 2>/dev/null || true
  echo "slurm_local: stopped ($dir)" >&2
}

status() {
  local name pidfile
  for name in munged slurmctld slurmd; do
    case "$name" in
      munged) pidfile="$dir/munge/munged.pid" ;;
      *) pidfile="$dir/run/$name.pid" ;;
    esac
    if pid_alive "$pidfile"; then echo "$name: running (pid $(cat "$pidfile"))"; else echo "$name: not running"; fi
  done
  if [[ -f "$conf" ]] && pid_alive "$dir/run/slurmctld.pid"; then
    sinfo
    squeue
  fi
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *)
    echo "usage: scripts/slurm_local.sh start|stop|status" >&2
    exit 2
    ;;
esac
