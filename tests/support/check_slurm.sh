#!/usr/bin/env bash
# The Slurm path against a real Slurm (label slurm): a throw-away one-node cluster on this
# machine (tools/slurm/local-cluster.sh: this machine's CPUs, 2 on the project's VM, its own
# munge key, free ports, a temporary folder), then
#   1. a 16-point sweep as a 4-shard array plus its merge (tools/slurm/sortlast-sweep.sbatch):
#      the merged file must equal the single-process sweep, wall-time fields aside;
#   2. the same array with one task cancelled mid-run (scancel ARRAY_1 once its shard file has
#      a record): the task ends CANCELLED, the merge stays pending (DependencyNeverSatisfied),
#      --rerun resubmits that task, which resumes its file, and a new merge; the merged file
#      must again equal the single-process sweep;
#   3. sortlast-mpi at 2 ranks through sbatch and srun --mpi=pmix (tools/slurm/sortlast-mpi.sbatch)
#      with --check-trace: the job must complete;
# and at the end the cluster is stopped (always, by a trap) and nothing of it may remain: no
# process that names its folder (slurmctld, slurmd, slurmstepd, munged, a job) and no folder.
#
#   tests/support/check_slurm.sh SORTLAST SORTLAST_MPI SOURCE_DIR WORK_DIR
#
# WORK_DIR (made afresh; it must be empty or one this script made) keeps the sweep files,
# the results and the logs for a look after a failure. Exit code 77 (CTest's SKIP_RETURN_CODE)
# with one line when the cluster cannot run here (not root, no Slurm or munge, daemons fail).
set -euo pipefail

prog=check_slurm
skip() { echo "$prog: SKIPPED: $*"; exit 77; }
fail() { echo "$prog: FAILED: $*" >&2; exit 1; }
step() { echo "$prog: [${SECONDS}s] $*"; }

[[ $# -eq 4 ]] || { echo "usage: $0 SORTLAST SORTLAST_MPI SOURCE_DIR WORK_DIR" >&2; exit 2; }
sortlast=$(realpath "$1") sortlast_mpi=$(realpath "$2") src=$(realpath "$3") work=$(realpath -m "$4")
[[ -x $sortlast ]] || fail "$1: not a program"
[[ -x $sortlast_mpi ]] || fail "$2: not a program"
sweep_script=$src/tools/slurm/sortlast-sweep.sbatch
mpi_script=$src/tools/slurm/sortlast-mpi.sbatch
cluster_script=$src/tools/slurm/local-cluster.sh

# A caller inside a Slurm allocation or with sbatch defaults set (SBATCH_PARTITION, ...) must
# not steer the jobs sent to the throw-away cluster.
for v in $(compgen -e); do
  case $v in SLURM_* | SBATCH_* | SRUN_* | SALLOC_* | SORTLAST_*) unset "$v" ;; esac
done

marker=.check_slurm
if [[ -e $work ]]; then
  [[ -e $work/$marker || -z $(ls -A "$work") ]] || fail "$work: not empty and not made by $prog"
  rm -rf "$work"
fi
mkdir -p "$work"
touch "$work/$marker"

# ---- the cluster, stopped by the trap whatever happens below

# Processes (not zombies, not this shell) whose command line or environment names the
# cluster's folder: its daemons, slurmstepd, and job processes (they inherit SLURM_CONF).
leftovers() {  # dir
  local f p
  for f in $(grep -lasF "$1" /proc/[0-9]*/cmdline /proc/[0-9]*/environ 2>/dev/null || true); do
    p=${f#/proc/} p=${p%%/*}
    [[ $p == "$$" ]] && continue
    [[ $(awk '{ print $3 }' "/proc/$p/stat" 2>/dev/null) == [!Z]* ]] || continue
    echo "$p($(cat "/proc/$p/comm" 2>/dev/null))"
  done | sort -u | xargs
}

cluster=""
cleanup() {
  local rc=$? left
  trap - EXIT
  if [[ -n $cluster ]]; then
    # our own children must not carry the cluster's folder in their environment (leftovers)
    unset SLURM_CONF
    if [[ -e $cluster/.local-slurm-cluster ]]; then
      "$cluster_script" stop "$cluster" || rc=1
    fi
    rmdir "$cluster" 2>/dev/null || true  # the empty folder a skipped start leaves
    left=$(leftovers "$cluster")
    if [[ -n $left ]]; then
      echo "$prog: FAILED: still running after stop: $left" >&2; rc=1
    elif [[ -e $cluster ]]; then
      echo "$prog: FAILED: $cluster still exists after stop" >&2; rc=1
    elif ((rc != 77)); then
      step "cluster stopped: no process of it left, $cluster removed"
    fi
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "$prog: FAILED: interrupted (SIGINT)" >&2; exit 130' INT
trap 'echo "$prog: FAILED: interrupted (SIGTERM)" >&2; exit 143' TERM

[[ $(id -u) -eq 0 ]] || skip "needs root to run slurmd and slurmctld (SlurmUser=root)"
# short: munged's socket path in it must stay under 108 bytes
cluster=$(mktemp -d /tmp/sortlast-slurm.XXXXXX)
rc=0
exports=$("$cluster_script" start "$cluster" 2>"$work/cluster-start.log") || rc=$?
if ((rc == 77)); then
  skip "$(grep -m 1 'skipped:' "$work/cluster-start.log" | sed 's/^local-cluster: skipped: //')"
elif ((rc != 0)); then
  cat "$work/cluster-start.log" >&2
  fail "local-cluster.sh start exited with $rc"
fi
eval "$exports"
step "$(grep -m 1 'cluster up' "$work/cluster-start.log" | sed 's/^local-cluster: //')"
srun --mpi=list 2>&1 | grep -qw pmix || skip "srun has no pmix plugin (apt-get install libpmix-dev)"

# ---- helpers

final_state() {
  case $1 in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | PREEMPTED | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE) return 0 ;;
    *) return 1 ;;
  esac
}
field() {  # job key: one field of the job's (first) record
  scontrol -o show job "$1" 2>/dev/null | head -n 1 | grep -o " $2=[^ ]*" | cut -d= -f2 || true
}
# Every wait ends by its own timeout or the test's deadline, whichever comes first, so that
# a stuck job fails the test (and the trap stops the cluster) well before CTest's TIMEOUT.
deadline=$((SECONDS + ${CHECK_SLURM_BUDGET_S:-240}))
give_up_at() {  # seconds -> the time to give up at
  echo $((SECONDS + $1 < deadline ? SECONDS + $1 : deadline))
}
# Waits for a job (or array task, JOB_TASK) to end; prints its final state.
wait_job() {  # job timeout_seconds
  local end s
  end=$(give_up_at "$2")
  while :; do
    s=$(field "$1" JobState)
    if final_state "$s"; then echo "$s"; return; fi
    ((SECONDS < end)) || fail "job $1 still ${s:-unknown} after $2 s"
    sleep 0.2
  done
}
# Every task of an array job with its state, "0:COMPLETED 1:CANCELLED ...", by task.
array_states() {  # job
  scontrol -o show job "$1" 2>/dev/null | sed -n 's/.* ArrayTaskId=\([^ ]*\) .*JobState=\([^ ]*\) .*/\1:\2/p' |
    sort -n | xargs
}
state_of() {  # results key: a value the sweep script saved
  # shellcheck disable=SC1091  # written by sortlast-sweep.sbatch
  (. "$1/slurm-sweep.env" && eval "echo \$$2")
}
records() { echo $(($(wc -l <"$1") - 1)); }  # complete lines but the header

# The two sweep files, equal but for wall-time fields (any key with "wall" in it, at any
# depth): the header (shard "1/1" after a merge), then the records in point order.
same_sweep() {  # expected actual
  python3 - "$1" "$2" <<'EOF'
import json, sys

def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if "wall" not in k}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x

def load(path):
    with open(path) as f:
        return [strip(json.loads(line)) for line in f]

want, got = load(sys.argv[1]), load(sys.argv[2])
points = [r["point"] for r in got[1:]]
if points != list(range(want[0]["points"])):
    sys.exit(f"{sys.argv[2]}: points {points}, expected 0..{want[0]['points'] - 1} in order")
for i, (w, g) in enumerate(zip(want, got)):
    if w != g:
        sys.exit(f"{sys.argv[2]}:{i + 1} differs from {sys.argv[1]}:{i + 1}:\n  {json.dumps(g)[:400]}\n  {json.dumps(w)[:400]}")
if len(want) != len(got):
    sys.exit(f"{sys.argv[2]}: {len(got)} lines, {sys.argv[1]}: {len(want)}")
print(f"identical to the single-process sweep, wall fields aside: header and {len(got) - 1} records")
EOF
}

# ---- the sweep: 16 points, a bandwidth axis (slowest) times a seeds axis, so point i draws
# seeds[i mod 4] noise samples per case. Shard 2/4 (array task 1) gets every point with 24
# seeds, about half a second each here, long enough to be cancelled after its first record;
# the other shards take a fraction of a second.
cat >"$work/base.toml" <<'EOF'
[scene]
volume = "skull"
screen = [256, 256]
views = 4
elevation_deg = 10.0
step = 2.0
[run]
n = [64]
methods = ["BS", "BSLMBRC"]
platform = "myrinet2000"
noise = "on"
EOF
cat >"$work/sweep.toml" <<'EOF'
[sweep]
scenario = "base.toml"
[grid]
"network.bandwidth_Bps,network.backbone_bandwidth_Bps" = { from = 10e6, to = 10e9, points = 4, scale = "log" }
seeds = [1, 24, 2, 3]
EOF
cache=$work/cache
export SORTLAST=$sortlast SORTLAST_CACHE_DIR=$cache

# The reference, in one process; it also fills the cache (the scene's subimages, the work
# traces) that every shard then reads: the shared cache the array script asks for.
step "single-process sweep"
"$sortlast" sweep "$work/sweep.toml" --out "$work/single.jsonl" --cache-dir "$cache" --jobs 2 --quiet \
  >"$work/single.log" 2>&1 || { cat "$work/single.log" >&2; fail "the single-process sweep failed"; }
step "single-process sweep: $(records "$work/single.jsonl") records"

# ---- 1. the array and its merge
step "array of 4 shards and its merge"
SORTLAST_RESULTS=$work/clean "$sweep_script" "$work/sweep.toml" 4 | tee "$work/clean-submit.log"
array=$(state_of "$work/clean" array_jobs) merge=$(state_of "$work/clean" merge_job)
s=$(wait_job "$merge" 90)
step "merge job $merge: $s; array job $array: $(array_states "$array")"
[[ $s == COMPLETED ]] || { cat "$work/clean/logs/"* >&2; fail "merge job $merge ended $s"; }
[[ $(array_states "$array") == "0:COMPLETED 1:COMPLETED 2:COMPLETED 3:COMPLETED" ]] ||
  fail "array $array: $(array_states "$array")"
same_sweep "$work/single.jsonl" "$work/clean/sweep.jsonl" || fail "the merged array differs from the single-process sweep"

# ---- 2. a shard cancelled mid-run, rerun, merged
step "array of 4 shards, task 1 cancelled mid-run"
killed=$work/killed
SORTLAST_RESULTS=$killed "$sweep_script" "$work/sweep.toml" 4 >"$work/killed-submit.log"
array=$(state_of "$killed" array_jobs) merge=$(state_of "$killed" merge_job)
shard=$killed/sweep-2of4.jsonl
end=$(give_up_at 60)
until [[ -f $shard ]] && (($(records "$shard") >= 1)); do
  s=$(field "${array}_1" JobState)
  ! final_state "$s" || fail "task ${array}_1 ended $s before it could be cancelled"
  ((SECONDS < end)) || fail "task ${array}_1 wrote no record in 60 s"
  sleep 0.05
done
scancel "${array}_1"
s=$(wait_job "${array}_1" 30)
n=$(records "$shard")
step "task ${array}_1 after scancel: $s, its shard file has $n of 4 records"
[[ $s == CANCELLED ]] || fail "task ${array}_1 ended $s, not CANCELLED"
((n >= 1 && n < 4)) || fail "the cancelled shard has $n records: it was not cancelled mid-run"
for t in 0 2 3; do
  s=$(wait_job "${array}_$t" 60)
  [[ $s == COMPLETED ]] || fail "task ${array}_$t ended $s"
done
# the merge can never run now: slurmctld says so once every task has ended
end=$(give_up_at 20)
until [[ $(field "$merge" Reason) == DependencyNeverSatisfied ]]; do
  ((SECONDS < end)) || fail "merge job $merge: $(field "$merge" JobState) ($(field "$merge" Reason)), not stuck"
  sleep 0.2
done
step "array job $array: $(array_states "$array"); merge job $merge: $(field "$merge" JobState) ($(field "$merge" Reason))"
SORTLAST_RESULTS=$killed "$sweep_script" --status "$work/sweep.toml" 4 | sed "s/^/  status: /"
SORTLAST_RESULTS=$killed "$sweep_script" --rerun "$work/sweep.toml" 4 1 | tee "$work/rerun.log"
retry=$(state_of "$killed" array_jobs) retry=${retry##* } merge2=$(state_of "$killed" merge_job)
[[ $retry != "$array" && $merge2 != "$merge" ]] || fail "--rerun submitted no new jobs"
s=$(wait_job "$merge2" 60)
step "rerun: task ${retry}_1 $(field "${retry}_1" JobState), old merge $merge $(field "$merge" JobState), new merge $merge2 $s"
[[ $s == COMPLETED ]] || { cat "$killed/logs/"* >&2; fail "merge job $merge2 ended $s"; }
[[ $(field "$merge" JobState) == CANCELLED ]] || fail "the stuck merge $merge was not cancelled"
kept=$(grep -h 'points run' "$killed/logs/sweep-${retry}_1.out") || fail "no summary in the rerun task's log"
step "rerun task's log: $kept"
[[ $kept == *"kept from before"* ]] || fail "the rerun task did not resume its file"
same_sweep "$work/single.jsonl" "$killed/sweep.jsonl" || fail "the merged rerun differs from the single-process sweep"

# ---- 3. sortlast-mpi at 2 ranks under srun (n = ranks: the CI's tiny-screen scene at n = 2)
step "sortlast-mpi at 2 ranks through sbatch and srun --mpi=pmix"
cat >"$work/mpi-tiny.toml" <<'EOF'
[scene]
volume = "skull"
screen = [6, 2]
views = 1
elevation_deg = 10.0
step = 2.0
[run]
n = [2]
methods = ["BS", "BSLMBRC", "BSLBR-zlib", "23swap-BR-raw", "directsend-MBR-RLE", "tree-BR-raw", "radixk2-BR-RLE"]
platform = "myrinet2000"
EOF
# --check-trace compares with the simulator's work traces, recorded here first
"$sortlast" run "$work/mpi-tiny.toml" --cache-dir "$cache" --out "$work/mpi-sim.json" >"$work/mpi-sim.log" 2>&1 ||
  { cat "$work/mpi-sim.log" >&2; fail "sortlast run of the MPI scenario failed"; }
job=$(cd "$work" && SORTLAST_MPI=$sortlast_mpi sbatch --parsable --nodes=1 --ntasks-per-node=2 \
  "$mpi_script" "$work/mpi-tiny.toml" --check-trace)
job=${job%%;*}
s=$(wait_job "$job" 60)
log=$work/sortlast-mpi-$job.out
step "sortlast-mpi job $job: $s, exit code $(field "$job" ExitCode)"
[[ $s == COMPLETED ]] || { cat "$log" >&2; fail "sortlast-mpi job $job ended $s"; }
grep -q '^2 ranks, .*results in results/mpi-tiny-mpi-'"$job"'.json' "$log" || { cat "$log" >&2; fail "no results line in $log"; }
python3 - "$work/results/mpi-tiny-mpi-$job.json" <<'EOF' || fail "the sortlast-mpi results are not the 7 cases at n = 2"
import json, sys
cases = json.load(open(sys.argv[1]))["cases"]
assert len(cases) == 7 and all(c["n"] == 2 for c in cases), cases
EOF
step "sortlast-mpi: $(grep -c ' error ' "$log") methods checked against the simulator's traces"

step "passed"
