#!/usr/bin/env bash
# A one-node Slurm cluster in a temporary folder, as root, without systemd: for trying
# `bfsim sweep --slurm` and for its end-to-end test. Debian packages: slurm-wlm, munge.
#
#   tools/slurm-local.sh start DIR   # munged + slurmctld + slurmd; waits until the node is idle
#   source DIR/env.sh                # SLURM_CONF (and the munge socket) for sbatch/squeue/sinfo
#   tools/slurm-local.sh stop DIR    # kills every daemon it started, by pid, and removes DIR
#   tools/slurm-local.sh logs DIR    # prints the daemons' logs
set -euo pipefail

cmd=${1:-}
dir=${2:-}
[[ -n "$cmd" && -n "$dir" ]] || { echo "usage: $0 start|stop|logs DIR" >&2; exit 2; }

logs() {
  for f in "$dir"/log/*.log; do
    [[ -f "$f" ]] || continue
    echo "===== $f"
    tail -n 60 "$f"
  done
}

stop() {
  # Jobs of this private cluster first, so that their steps end before the daemons.
  if [[ -f "$dir/slurm.conf" ]] && [[ -f "$dir/run/slurmctld.pid" ]]; then
    SLURM_CONF="$dir/slurm.conf" timeout 10 scancel --quiet --user=root 2>/dev/null || true
    sleep 1
  fi
  for name in slurmd slurmctld munged; do
    local pf="$dir/run/$name.pid"
    if [[ -f "$pf" ]]; then
      local pid
      pid=$(cat "$pf")
      if [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
      fi
    fi
  done
  rm -rf "$dir"
}

start() {
  for p in munged slurmctld slurmd sinfo sbatch; do
    command -v "$p" >/dev/null || { echo "slurm-local: $p not found: apt-get install -y slurm-wlm munge" >&2; exit 1; }
  done
  mkdir -p "$dir"/{run,log,spool/ctld,spool/d,state,munge}
  dir=$(cd "$dir" && pwd)
  chmod 700 "$dir/munge"
  # munge: a fresh key, its own socket, pid file, log and seed in DIR.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
         --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
         --seed-file="$dir/munge/munge.seed"
  local host cpus mem port
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  port=$(( 20000 + RANDOM % 20000 ))
  cat > "$dir/slurm.conf" <<EOF
ClusterName=bfsimlocal
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
MinJobAge=300
SchedulerParameters=defer_batch
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  cat > "$dir/env.sh" <<EOF
export SLURM_CONF=$dir/slurm.conf
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$dir/slurm.conf" -i
  slurmd -f "$dir/slurm.conf"
  for _ in $(seq 1 60); do
    if sinfo -h -N -o '%T' 2>/dev/null | grep -qx 'idle'; then
      echo "slurm-local: node $host idle ($cpus CPUs); source $dir/env.sh"
      return 0
    fi
    sleep 1
  done
  echo "slurm-local: the node did not become idle within 60 s" >&2
  sinfo -N -l >&2 || true
  logs >&2
  return 1
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  logs) logs ;;
  *) echo "usage: $0 start|stop|logs DIR" >&2; exit 2 ;;
esac
