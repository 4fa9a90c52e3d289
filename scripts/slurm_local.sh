#!/usr/bin/env bash
# Brings up / tears down a private single-node Slurm cluster (Debian 12: Slurm
# 22.05 + MUNGE 0.5) for tests. Everything lives under DIR: config, munge key and
# socket, spool/state dirs, logs and pid files. The system-wide /etc/slurm and
# /etc/munge are never read or modified: clients find the cluster via SLURM_CONF,
# and slurm.conf's AuthInfo points Slurm at the private munged's socket.
#
#   slurm_local.sh install      apt-get install slurm-wlm and munge if missing
#   slurm_local.sh start DIR    start munged, slurmctld, slurmd; wait for idle node;
#                               print the exports a caller needs (eval "$(...)")
#   slurm_local.sh stop DIR     stop the daemons started for DIR (by pid file)
#
# Ports can be overridden with SLURM_LOCAL_CTLD_PORT / SLURM_LOCAL_SLURMD_PORT.
set -euo pipefail

die() { echo "slurm_local.sh: $*" >&2; exit 1; }

# fail_start DIR MSG [LOG]: undo a partial start (no half cluster lingers) and
# die with MSG, the last fatal/error line of LOG (the likely cause) and its path.
fail_start() {
  local why=""
  [ -n "${3:-}" ] && why=$(grep -hE 'fatal|[Ee]rror' "$3" 2>/dev/null | tail -n 1 | cut -c1-200)
  cmd_stop "$1" >/dev/null 2>&1 || true
  die "$2${why:+ ($why)}${3:+, see $3}"
}

usage() { die "usage: $0 install | start DIR | stop DIR"; }

cmd_install() {
  local need=() b
  for b in slurmctld slurmd sbatch; do
    command -v "$b" >/dev/null || { need+=(slurm-wlm); break; }
  done
  command -v munged >/dev/null || need+=(munge)
  [ "${#need[@]}" -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  # The package scripts try to start the system services; in a container
  # policy-rc.d usually denies that, which is what we want anyway.
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${need[@]}" >/dev/null || die "apt-get install ${need[*]} failed"
}

# proc_alive PID NAME: true if PID is a live (non-zombie) process named NAME.
# Checking the name guards against killing an unrelated process that reused a
# stale pid; zombies count as dead (this container's init reaps them lazily).
proc_alive() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  [[ $stat == "$1 ($2) "[^Z]* ]]
}

# pid_alive PIDFILE NAME: true if PIDFILE names a live process called NAME.
pid_alive() {
  local pid
  [ -s "$1" ] || return 1
  pid=$(tr -dc '0-9' <"$1")
  [ -n "$pid" ] && proc_alive "$pid" "$2"
}

# stop_daemon PIDFILE NAME: SIGTERM, wait up to 20 s for the pid (the daemons
# remove their pid file before they are fully gone), then SIGKILL.
stop_daemon() {
  local pidfile=$1 name=$2 pid i
  if pid_alive "$pidfile" "$name"; then
    pid=$(tr -dc '0-9' <"$pidfile")
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 100; i++)); do
      proc_alive "$pid" "$name" || break
      sleep 0.2
    done
    if proc_alive "$pid" "$name"; then
      kill -KILL "$pid" 2>/dev/null || true
      sleep 0.2
    fi
  fi
  rm -f "$pidfile"
}

# kill_tree PID: SIGKILL PID and all its descendants (a job step's processes).
kill_tree() {
  local pids=$1 all=$1 next
  while [ -n "$pids" ]; do
    next=$(ps -o pid= --ppid "${pids// /,}" 2>/dev/null | tr -s ' \n' ' ') || true
    pids=${next# }; pids=${pids% }
    if [ -n "$pids" ]; then all="$all $pids"; fi
  done
  # shellcheck disable=SC2086 # word splitting of the pid list is intended
  kill -KILL $all 2>/dev/null || true
}

# Job steps run in slurmstepd processes that outlive slurmd (reparented to
# init); normally scancel has ended them. Leftovers are ours if they hold a unix
# socket under our spool dir (slurmstepd overwrites its environ with its
# process title, so SLURM_CONF cannot identify them).
stop_stepds() {
  local spool=$1 inodes p fd
  inodes=$(awk -v d="$spool/" 'index($8, d) == 1 { printf "socket:[%s]\n", $7 }' /proc/net/unix)
  [ -n "$inodes" ] || return 0
  for p in /proc/[0-9]*; do
    proc_alive "${p#/proc/}" slurmstepd || continue
    for fd in "$p"/fd/*; do
      if grep -qxF "$(readlink "$fd" 2>/dev/null)" <<<"$inodes"; then
        kill_tree "${p#/proc/}"
        break
      fi
    done
  done
}

cmd_stop() {
  local dir=$1
  [ -d "$dir" ] || return 0
  dir=$(cd "$dir" && pwd -P)
  # Cancel jobs first (and give them 15 s to go) so slurmd cleans up its steps
  # and their processes while it still runs.
  if pid_alive "$dir/run/slurmctld.pid" slurmctld && pid_alive "$dir/run/slurmd.pid" slurmd; then
    export SLURM_CONF=$dir/slurm.conf
    timeout 10 scancel --full >/dev/null 2>&1 || true
    local i
    for ((i = 0; i < 75; i++)); do
      [ -z "$(timeout 5 squeue -h 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  stop_daemon "$dir/run/slurmd.pid" slurmd
  stop_daemon "$dir/run/slurmctld.pid" slurmctld
  stop_stepds "$dir/spool"
  stop_daemon "$dir/run/munged.pid" munged
}

cmd_start() {
  local dir=$1
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd -P)
  local conf=$dir/slurm.conf sock=$dir/munge/munge.socket
  local host ctld_port=${SLURM_LOCAL_CTLD_PORT:-26817} slurmd_port=${SLURM_LOCAL_SLURMD_PORT:-26818}
  host=$(hostname -s)

  if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    die "slurm-wlm/munge not installed (run: $0 install)"
  fi
  [ "$(id -u)" -eq 0 ] || die "start must run as root (SlurmUser=SlurmdUser=root)"

  # Idempotent: an already running cluster is reused; a half-dead one restarted.
  if pid_alive "$dir/run/munged.pid" munged && pid_alive "$dir/run/slurmctld.pid" slurmctld \
    && pid_alive "$dir/run/slurmd.pid" slurmd; then
    echo "export SLURM_CONF=$conf"
    return 0
  fi
  cmd_stop "$dir"

  # munged refuses group/other-writable dirs and a key readable by others, and
  # wants the socket dir executable by all (clients of any user connect to it).
  mkdir -p "$dir/munge" "$dir/run" "$dir/log" "$dir/state" "$dir/spool"
  chmod 0755 "$dir" "$dir/munge" "$dir/run" "$dir/log" "$dir/state" "$dir/spool"
  if [ ! -s "$dir/munge/munge.key" ]; then
    if command -v mungekey >/dev/null; then
      mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
    else
      dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    fi
  fi
  chmod 0400 "$dir/munge/munge.key"

  # Half of RAM, capped at 4 GiB: enough for tests, always below what slurmd
  # detects (a node reporting less memory than configured gets drained).
  local mem cpus
  mem=$(awk '/^MemTotal:/ { m = int($2 / 1024 / 2); print (m > 4096 ? 4096 : m) }' /proc/meminfo)
  cpus=$(nproc)

  # Non-default ports avoid clashing with a real slurmctld/slurmd (6817/6818).
  # cons_tres + CR_CPU schedules single CPUs, so array tasks share the node.
  # linuxproc/task none: no cgroup support is needed (often absent in containers).
  # batch_sched_delay=0,sched_interval=1: start queued batch/array tasks within
  # ~1 s instead of the 2-3 s defaults meant for busy production clusters.
  cat >"$conf" <<EOF
# Generated by scripts/slurm_local.sh; private test cluster, regenerated on start.
ClusterName=capsuletest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$dir/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
InactiveLimit=0
KillWait=5
MinJobAge=60
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
  # An empty private plugstack keeps Debian's /etc/slurm/plugstack.conf out.
  : >"$dir/plugstack.conf"

  # Logs of a previous run would confuse failure diagnosis.
  rm -f "$dir/log/"*.log "$dir/log/"*.out
  export SLURM_CONF=$conf

  munged --socket="$sock" --key-file="$dir/munge/munge.key" --pid-file="$dir/run/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" \
    >>"$dir/log/munged.out" 2>&1 || fail_start "$dir" "munged failed to start" "$dir/log/munged.log"
  # -c: start from a clean state (no jobs/node states from an earlier run).
  slurmctld -c >>"$dir/log/slurmctld.out" 2>&1 \
    || fail_start "$dir" "slurmctld failed to start" "$dir/log/slurmctld.log"
  slurmd -N "$host" >>"$dir/log/slurmd.out" 2>&1 \
    || fail_start "$dir" "slurmd failed to start" "$dir/log/slurmd.log"

  local i d state=""
  for ((i = 0; i < 120; i++)); do
    state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
    [ "$state" = idle ] && break
    # A daemon is dead if its pid file names no live process; a missing pid
    # file only counts after 5 s (it is written just after forking).
    for d in slurmctld slurmd; do
      if [ -e "$dir/run/$d.pid" ] || [ "$i" -ge 10 ]; then
        pid_alive "$dir/run/$d.pid" "$d" || fail_start "$dir" "$d died" "$dir/log/$d.log"
      fi
    done
    sleep 0.5
  done
  [ "$state" = idle ] \
    || fail_start "$dir" "node $host not idle after 60 s (state '${state:-none}'), see $dir/log/slurmctld.log and $dir/log/slurmd.log"
  echo "export SLURM_CONF=$conf"
}

case "${1:-}" in
  install) [ $# -eq 1 ] || usage; cmd_install ;;
  start) [ $# -eq 2 ] || usage; cmd_start "$2" ;;
  stop) [ $# -eq 2 ] || usage; cmd_stop "$2" ;;
  *) usage ;;
esac
