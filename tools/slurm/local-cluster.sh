#!/usr/bin/env bash
# A real, throw-away, single-node Slurm cluster on this machine, for tests of the Slurm
# path (sbatch scripts, job arrays, dependencies, srun --mpi=pmix).
#
#   eval "$(tools/slurm/local-cluster.sh start DIR)"   # prints: export SLURM_CONF=DIR/slurm.conf
#   sbatch --wrap hostname ...
#   tools/slurm/local-cluster.sh stop DIR             # kills every daemon and job, removes DIR
#
# Everything lives in DIR: munge key and socket, slurm.conf, state, spool, logs, pid files.
# Nothing is written under /etc, /run or /var and the TCP ports are picked free on each
# start, so it runs beside a system Slurm/munge or another copy of itself.
# Needs root (SlurmUser=root: jobs run as the submitting user, and only root's slurmd can
# start them) and the Debian packages slurm-wlm, munge, and libpmix-dev for srun --mpi=pmix.
# Exit code 77 (CTest's SKIP_RETURN_CODE) with a one-line reason on stderr when this machine
# cannot run the cluster; 1 for a usage error. Only the export line goes to stdout.
set -euo pipefail

prog=local-cluster
skip() { echo "$prog: skipped: $*" >&2; exit 77; }
die() { echo "$prog: error: $*" >&2; exit 1; }
note() { echo "$prog: $*" >&2; }

# The daemons carry this in their environment (so do the slurmstepd they fork), which lets
# stop find step daemons left behind by a slurmd that died, without matching on names.
marker_var=LOCAL_SLURM_CLUSTER_DIR

# pid of a daemon from its pid file, only if that pid still runs the expected program
# and has not exited (a stale pid file must never make us kill a process that reused it).
live_pid() {  # file comm
  local f=$1 comm=$2 pid
  [[ -s $f ]] || return 1
  pid=$(tr -dc 0-9 <"$f")
  [[ -n $pid && -r /proc/$pid/stat ]] || return 1
  # /proc/PID/stat starts "pid (comm) state"; a zombie (Z) has exited already.
  [[ $(cat "/proc/$pid/stat" 2>/dev/null) == "$pid ($comm) "[!Z]* ]] || return 1
  echo "$pid"
}

# Waits up to $2 seconds (wall clock, so a loaded machine does not stretch it) for every
# pid in $1 (space separated) to be gone; a zombie (dead, not yet reaped) counts as gone.
wait_gone() {
  local pids=$1 end=$((SECONDS + $2)) p alive
  while :; do
    alive=""
    for p in $pids; do
      [[ -d /proc/$p && $(awk '{ print $3 }' "/proc/$p/stat" 2>/dev/null) != Z ]] && alive+=" $p"
    done
    [[ -z $alive ]] && return 0
    ((SECONDS < end)) || { echo "$alive"; return 1; }
    sleep 0.1
  done
}

# TERM, then KILL whatever is left after the grace period.
terminate() {  # "pids" grace_seconds
  local pids=$1 left
  [[ -n ${pids// /} ]] || return 0
  # shellcheck disable=SC2086  # a list of pids
  kill -TERM $pids 2>/dev/null || true
  if ! left=$(wait_gone "$pids" "$2"); then
    # shellcheck disable=SC2086
    kill -KILL $left 2>/dev/null || true
    wait_gone "$left" 3 >/dev/null || true
  fi
}

# Processes whose environment names this DIR, plus all their descendants (job processes
# inherit the submitter's environment, not the daemon's, so they are found as children).
cluster_processes() {  # dir
  local dir=$1 s p line ppid queue=() i
  declare -A kids=() seen=()
  # One grep over every environment (-z: entries are NUL-separated), not a fork per process.
  for s in $(grep -lzxF "$marker_var=$dir" /proc/[0-9]*/environ 2>/dev/null || true); do
    p=${s#/proc/}; queue+=("${p%/environ}")
  done
  ((${#queue[@]})) || return 0
  for s in /proc/[0-9]*/stat; do
    p=${s#/proc/}; p=${p%/stat}
    read -r line 2>/dev/null <"$s" || continue
    read -r _ ppid _ <<<"${line##*) }"  # fields after "pid (comm) ": state, ppid, ...
    kids[$ppid]+=" $p"
  done
  for ((i = 0; i < ${#queue[@]}; i++)); do
    p=${queue[i]}
    [[ -n ${seen[$p]:-} || $p == "$$" ]] && continue
    seen[$p]=1
    echo "$p"
    # shellcheck disable=SC2206
    queue+=(${kids[$p]:-})
  done
}

# Free TCP ports below the kernel's ephemeral range (so an outgoing connection cannot take
# them between now and the daemons' bind): every port in /proc/net/tcp{,6} counts as used.
free_ports() {  # count
  local want=$1 lo=20000 hi=32000 used port picked=() tries
  used=$(awk 'FNR > 1 { split($2, a, ":"); print a[2] }' /proc/net/tcp /proc/net/tcp6 2>/dev/null |
    while read -r hex; do echo $((16#$hex)); done | sort -u)
  for ((tries = 0; ${#picked[@]} < want && tries < 1000; tries++)); do
    port=$((lo + RANDOM % (hi - lo)))
    grep -qx "$port" <<<"$used" && continue
    [[ " ${picked[*]} " == *" $port "* ]] && continue
    picked+=("$port")
  done
  ((${#picked[@]} == want)) || return 1
  echo "${picked[@]}"
}

print_logs() {  # dir
  local f
  for f in "$1"/log/*.log "$1"/munge/munged.log; do
    [[ -s $f ]] || continue
    echo "---- $f (last 30 lines)" >&2
    tail -n 30 "$f" >&2
  done
}

cmd_start() {
  local dir=$1
  [[ $(id -u) -eq 0 ]] || skip "needs root (SlurmUser=root)"
  local b
  for b in munged munge slurmctld slurmd sinfo scontrol squeue scancel sbatch srun; do
    command -v "$b" >/dev/null 2>&1 || skip "$b not found (apt-get install slurm-wlm munge)"
  done

  dir=$(realpath -m "$dir")
  if [[ -e $dir ]]; then
    [[ -d $dir && -z $(ls -A "$dir") ]] || die "$dir exists and is not an empty directory"
  fi
  # A unix socket path is limited to 107 bytes; munged fails with an obscure error past it.
  ((${#dir} + 20 < 108)) || die "$dir is too long for a unix socket path; use a shorter one"
  mkdir -p "$dir"/{munge,state,spool,log}
  # munged refuses a socket unless every directory above it is searchable by all (mktemp -d
  # makes 0700) and none is writable by group/other without the sticky bit.
  chmod 0755 "$dir" "$dir/munge"
  touch "$dir/.local-slurm-cluster"  # stop removes only directories bearing this
  # Only the Slurm daemons get the marker: this script must not find (and kill) itself.
  local mark=("$marker_var=$dir")

  # If anything below fails, leave nothing running and nothing on disk
  # (a subshell: cmd_stop's own exit must not replace the exit code 77 or 1 under way).
  trap 'if (($?)); then print_logs "$dir"; (cmd_stop "$dir") >/dev/null 2>&1 || true; fi' EXIT

  # ---- munge: its own key and socket; slurm.conf's AuthInfo points every daemon and
  # every client command (sbatch, srun, ...) at that socket, so no environment is needed.
  local key=$dir/munge/munge.key sock=$dir/munge/munge.socket
  if command -v mungekey >/dev/null 2>&1; then
    mungekey --create --keyfile="$key" --bits=1024
  else
    dd if=/dev/urandom of="$key" bs=128 count=1 status=none
  fi
  chmod 0600 "$key"
  munged --socket="$sock" --key-file="$key" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
    </dev/null >/dev/null 2>&1 || skip "munged did not start (see $dir/munge/munged.log)"
  munge -S "$sock" -n </dev/null | unmunge -S "$sock" >/dev/null 2>&1 ||
    skip "munge credentials do not round-trip through $sock"

  # ---- slurm.conf
  local node ports ctld_port slurmd_port hw mem_mib
  node=$(hostname -s)
  ports=$(free_ports 2) || skip "no free TCP ports in 20000-32000"
  read -r ctld_port slurmd_port <<<"$ports"
  # slurmd -C prints this machine's real topology as a NodeName line; declaring the same
  # avoids slurmd's "reconfigured socket/core boundaries" and a DRAIN on a mismatch.
  hw=$(slurmd -C 2>/dev/null | head -n 1 | grep -o -E '(CPUs|Boards|SocketsPerBoard|CoresPerSocket|ThreadsPerCore)=[0-9]+' | xargs) || true
  [[ $hw == *CPUs=* ]] || hw="CPUs=$(nproc)"
  # Declared memory must not exceed what slurmd finds or the node is drained; keep a margin
  # (10%, at least 512 MiB) for the daemons and page cache.
  mem_mib=$(awk '/^MemTotal:/ { m = int($2 / 1024); d = int(m / 10); if (d < 512) d = 512; print (m > d ? m - d : 1) }' /proc/meminfo)

  cat >"$dir/slurm.conf" <<EOF
# Written by tools/slurm/local-cluster.sh; removed by its stop.
ClusterName=local
# The name(address) form: no DNS lookup of this machine's host name is needed.
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No mail, no accounting database (so no sacct: read job states with scontrol show job,
# which keeps finished jobs for MinJobAge seconds).
MailProg=/bin/true
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MinJobAge=300
# Containers rarely give a delegated cgroup tree: track job processes by parent pid and
# do no CPU binding, so no cgroup.conf is needed.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# Cores are the consumable resource, memory is not (a job without --mem would otherwise
# hold the whole node's memory and serialize everything behind it).
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
# Schedule a submitted or newly eligible job within ~1 s instead of batching for 3 s:
# a test's job chains (array -> dependent merge) then take seconds, not tens of seconds.
SchedulerParameters=batch_sched_delay=0
# srun picks PMIx explicitly (--mpi=pmix, as the study's sbatch script does); plain srun
# of a non-MPI program needs no PMI server.
MpiDefault=none
# Quick teardown: SIGKILL 5 s after SIGTERM on scancel or time limit (default 30 s).
KillWait=5
# A node that was DOWN (slurmd killed and restarted by hand) comes back by itself.
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 $hw RealMemory=$mem_mib State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

  # ---- daemons (they daemonize themselves and write the pid files named above). Their
  # stdio goes to /dev/null so that a caller's $(...) or a CTest pipe is not held open.
  export SLURM_CONF=$dir/slurm.conf
  env "${mark[@]}" slurmctld -f "$dir/slurm.conf" </dev/null >/dev/null 2>&1 || skip "slurmctld did not start"
  env "${mark[@]}" slurmd -f "$dir/slurm.conf" -N "$node" </dev/null >/dev/null 2>&1 || skip "slurmd did not start"

  # The node goes UNKNOWN -> IDLE once slurmd has registered with slurmctld (well under a
  # second here). The pid files get 2 s to appear; after that both daemons must be alive.
  local state="" start=$SECONDS
  while ((SECONDS - start < 30)); do
    state=$(sinfo -h -n "$node" -o %T 2>/dev/null || true)
    [[ $state == idle ]] && break
    if ((SECONDS - start >= 2)); then
      live_pid "$dir/slurmctld.pid" slurmctld >/dev/null || skip "slurmctld exited"
      live_pid "$dir/slurmd.pid" slurmd >/dev/null || skip "slurmd exited"
    fi
    sleep 0.1
  done
  [[ $state == idle ]] || skip "node $node is '${state:-not reported}' after 30 s, not idle"

  trap - EXIT
  note "cluster up: node $node ($hw), slurmctld :$ctld_port, slurmd :$slurmd_port, in $dir"
  echo "export SLURM_CONF=$dir/slurm.conf"
}

cmd_stop() {
  local dir pids
  dir=$(realpath -m "$1")
  if [[ ! -e $dir/.local-slurm-cluster ]]; then
    [[ -e $dir ]] && die "$dir was not made by '$prog start'; not touching it"
    return 0  # already stopped
  fi
  export SLURM_CONF=$dir/slurm.conf

  # Cancel jobs first while slurmctld and slurmd are up, so their steps end the normal way
  # (SIGTERM, then SIGKILL after KillWait); with slurmd gone there is no one to end them.
  if live_pid "$dir/slurmctld.pid" slurmctld >/dev/null && live_pid "$dir/slurmd.pid" slurmd >/dev/null; then
    local jobs end=$((SECONDS + 10))
    jobs=$(squeue -h -o %i 2>/dev/null | tr '\n' ' ' || true)
    if [[ -n ${jobs// /} ]]; then
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null || true
      while [[ -n $(squeue -h -o %i 2>/dev/null || true) ]] && ((SECONDS < end)); do sleep 0.2; done
    fi
  fi

  # slurmd before slurmctld, so the controller does not wait on a node being shut down.
  # slurmctld exits within a second when all is well, but spends ~10 s (MessageTimeout)
  # on RPCs to a node that died; its state is thrown away, so it gets 3 s, then SIGKILL.
  terminate "$(live_pid "$dir/slurmd.pid" slurmd || true)" 10
  terminate "$(live_pid "$dir/slurmctld.pid" slurmctld || true)" 3
  # Anything left of this cluster: a slurmstepd that outlived slurmd, and its job processes.
  terminate "$(cluster_processes "$dir" | xargs)" 3
  terminate "$(live_pid "$dir/munge/munged.pid" munged || true)" 5

  pids=$(cluster_processes "$dir" | xargs)
  [[ -z $pids ]] || die "processes of this cluster still alive: $pids"
  rm -rf "$dir"
}

case "${1:-}" in
  start) [[ $# -eq 2 ]] || die "usage: $0 start DIR"; cmd_start "$2" ;;
  stop) [[ $# -eq 2 ]] || die "usage: $0 stop DIR"; cmd_stop "$2" ;;
  *) die "usage: $0 start DIR | stop DIR" ;;
esac
