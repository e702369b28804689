#!/usr/bin/env bash
# A sortlast sweep as a Slurm job array: N shards (`sortlast sweep --shard K/N`), each writing
# its own file in a shared results folder, and a merge job (`sortlast merge`) that runs once
# every shard succeeded. Run it as a command (on a login node); it submits its own jobs:
#
#   tools/slurm/sortlast-sweep.sbatch SWEEP.toml N                   # N shards and the merge
#   tools/slurm/sortlast-sweep.sbatch --status SWEEP.toml N          # points per shard, job states
#   tools/slurm/sortlast-sweep.sbatch --rerun SWEEP.toml N [TASK,...]  # failed shards again
#
# e.g. SORTLAST=$PWD/build/sortlast tools/slurm/sortlast-sweep.sbatch scenarios/whatif-network.toml 16
# (`sbatch tools/slurm/sortlast-sweep.sbatch SWEEP.toml N` works too: a small job that submits.)
#
# Settings, from the environment at submission. They are saved in the results folder
# (slurm-sweep.env), so the jobs and a later --status or --rerun use the same ones:
#   SORTLAST             the program (default: `sortlast` on PATH), at a path every node sees
#   SORTLAST_RESULTS     the results folder (default ./NAME-results, NAME the sweep file's name
#                        without .toml). It must be on a file system every node sees (home, NFS,
#                        Lustre, ...): the shards write there and the merge job reads them all.
#                        It holds NAME-KofN.jsonl (shard K of N), NAME.jsonl (the merged file, as
#                        one `sortlast sweep` writes it), logs/ (one log per job), slurm-sweep.env.
#   SORTLAST_CACHE_DIR   the subimage and work-trace cache (default RESULTS/cache). Shared (every
#                        node sees it, the default): each scene is rendered and each work trace
#                        recorded once, by the first shard that needs it, and the others read
#                        it. (Shards that start together on an empty cache may each render the
#                        same scene: safe, entries are written atomically, only not saved.) Or
#                        per node, a local path like /tmp/$USER/sortlast-cache (the same path on
#                        every node): then every node renders the scenes and records the traces
#                        its shards need itself, once - a run's render and record phase, paid
#                        per node instead of once; the replays, most of a big sweep, cost the same.
#   SORTLAST_SBATCH_ARGS extra sbatch options for every job, e.g. "--partition=short
#                        --time=04:00:00 --cpus-per-task=4" (sbatch's own SBATCH_PARTITION,
#                        SBATCH_TIMELIMIT, ... work as well). Each job asks for 1 CPU and an
#                        hour (the #SBATCH lines below); a shard simulates --cpus-per-task cases
#                        at a time (sortlast sweep --jobs).
#
# A shard resumes its file (--resume, always): a task requeued after preemption or a node failure
# (--requeue; Slurm starts it again about 2 minutes later), or submitted again, keeps the points
# it finished and runs the rest; a record cut short is dropped and its point runs again. Nothing
# is lost but the points that were running.
#
# What a failed shard looks like: its array task ends FAILED, CANCELLED, TIMEOUT, NODE_FAIL or
# OUT_OF_MEMORY (`scontrol show job ARRAYJOB_TASK`, its log in RESULTS/logs/NAME-ARRAYJOB_TASK.out)
# and the merge waits for ever: squeue shows it PD with reason (DependencyNeverSatisfied). Then
#   SORTLAST_RESULTS=RESULTS tools/slurm/sortlast-sweep.sbatch --rerun SWEEP.toml N TASK[,TASK...]
# submits those tasks again (same task numbers, each continuing its file) and a new merge that
# waits for them (afterok) and for any task of the earlier arrays still queued (afterany), and
# cancels the stuck merge. Without TASKs it reruns every shard whose file is incomplete and whose
# task is not queued. --status prints each shard's points and that command. The merge job checks
# every shard file itself and, if one is incomplete, fails naming them and the rerun command.
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail

prog="sortlast-sweep"
die() { echo "$prog: error: $*" >&2; exit 1; }
note() { echo "$prog: $*"; }
usage() {
  die "usage: $prog SWEEP.toml N | --status SWEEP.toml N | --rerun SWEEP.toml N [TASK,...] (--help)"
}

state_name=slurm-sweep.env

# ---- settings, saved at submission: the jobs and --rerun read them back, whatever their
# environment and working directory
save_state() {
  local tmp=$results/.$state_name.$$
  {
    echo "# Written by tools/slurm/sortlast-sweep.sbatch: this sweep's settings and Slurm jobs."
    printf 'sweep=%q\n' "$sweep"
    printf 'shards=%q\n' "$shards"
    printf 'sortlast=%q\n' "$sortlast"
    printf 'cache=%q\n' "$cache"
    printf 'script=%q\n' "$script"
    printf 'sbatch_args=%q\n' "$sbatch_args"
    printf 'array_jobs=%q\n' "$array_jobs"  # every array submitted, oldest first
    printf 'merge_job=%q\n' "$merge_job"    # the merge job that will join the shards
  } >"$tmp"
  mv -f "$tmp" "$results/$state_name"  # renamed: a job reading it never sees half a file
}

load_state() {  # results
  results=$1
  [[ -f $results/$state_name ]] ||
    die "$results: no sweep was submitted there (no $state_name; set SORTLAST_RESULTS to the folder the submission printed)"
  # shellcheck disable=SC1090  # written by save_state above
  source "$results/$state_name"
  name=$(basename "$sweep" .toml)
}

# Where the results of SWEEP go (SORTLAST_RESULTS, else ./NAME-results), as an absolute path.
results_for() {  # sweep
  realpath -m "${SORTLAST_RESULTS:-$PWD/$(basename "$1" .toml)-results}"
}

# ---- shard files: K-th of N holds the points i with i mod N = K - 1, as many as
# (P - K + N) / N of the sweep's P points
shard_file() { echo "$results/$name-$1of$shards.jsonl"; }

points_in_sweep() {  # from the first shard file that has a header; empty if none has
  local k f p
  for ((k = 1; k <= shards; k++)); do
    f=$(shard_file "$k")
    [[ -s $f ]] || continue
    p=$(head -n 1 "$f" | grep -o '"points":[0-9]*' | cut -d: -f2) || true
    [[ -n $p ]] && { echo "$p"; return; }
  done
  return 0
}

# Records in a shard file: its complete lines (each ends with a newline; the one a kill cut
# short does not) but the header. -1 when there is no file or it is another shard's.
shard_records() {  # k
  local f
  f=$(shard_file "$1")
  if [[ -s $f ]] && head -n 1 "$f" | grep -q "\"shard\":\"$1/$shards\""; then
    echo $(($(wc -l <"$f") - 1))
  else
    echo -1
  fi
}

# Still to run or running (any state but a final one).
active() {
  case $1 in
    '' | COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | PREEMPTED | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE) return 1 ;;
    *) return 0 ;;
  esac
}

# ---- job states, from slurmctld (it forgets finished jobs after MinJobAge, 5 min by default)
declare -A task_state=() active_arrays=()
read_task_states() {  # task -> state (the latest array that ran it wins); arrays with tasks to run
  local j line t s lo hi part
  task_state=() active_arrays=()
  for j in $array_jobs; do
    while read -r line; do
      t=$(grep -o 'ArrayTaskId=[^ ]*' <<<"$line" | cut -d= -f2) || continue
      s=$(grep -o 'JobState=[^ ]*' <<<"$line" | cut -d= -f2) || continue
      if active "$s"; then active_arrays[$j]=1; fi
      # a pending remainder is one record with a task list: "2-5", "1,3,7-9" or "0-9%4"
      for part in ${t//,/ }; do
        part=${part%%%*}
        lo=${part%-*} hi=${part#*-}
        for ((t = lo; t <= hi; t++)); do task_state[$t]=$s; done
      done
    done < <(scontrol -o show job "$j" 2>/dev/null || true)
  done
  return 0
}

job_state() {  # job id -> its state, or nothing once slurmctld has forgotten it
  scontrol -o show job "$1" 2>/dev/null | grep -o 'JobState=[^ ]*' | head -n 1 | cut -d= -f2 || true
}

rerun_command() {  # tasks
  printf 'SORTLAST_RESULTS=%q %q --rerun %q %q %s\n' "$results" "$script" "$sweep" "$shards" "$1"
}

# One line per shard; sets `incomplete` (tasks, comma separated, not queued or running) and
# `pending` (tasks incomplete but still queued or running).
check_shards() {  # verbose (1: print every shard, 0: only the incomplete ones)
  local verbose=$1 k t n want total state
  total=$(points_in_sweep)
  incomplete="" pending=""
  for ((k = 1; k <= shards; k++)); do
    t=$((k - 1))
    n=$(shard_records "$k")
    state=${task_state[$t]:-}
    if [[ -n $total ]]; then
      want=$(((total - k + shards) / shards))
      ((k <= total)) || want=0
    else
      want="?"
    fi
    if [[ $n == "$want" ]]; then
      ((verbose)) && echo "shard $k/$shards (task $t): complete, $n points${state:+ (task $state)}"
      continue
    fi
    if active "$state"; then
      pending+=${pending:+,}$t
    else
      incomplete+=${incomplete:+,}$t
    fi
    if ((n < 0)); then
      echo "shard $k/$shards (task $t): no results file $(shard_file "$k")${state:+ (task $state)}"
    else
      echo "shard $k/$shards (task $t): $n of $want points in $(shard_file "$k")${state:+ (task $state)}"
    fi
  done
  return 0
}

# ---- inside the jobs

run_task() {  # results
  load_state "$1"
  [[ -n ${SLURM_ARRAY_TASK_ID:-} ]] || die "--task runs as a task of the array job"
  local k=$((SLURM_ARRAY_TASK_ID + 1))
  ((k >= 1 && k <= shards)) || die "array task $SLURM_ARRAY_TASK_ID: not a shard of $shards"
  note "shard $k/$shards of $sweep: job ${SLURM_ARRAY_JOB_ID}_$SLURM_ARRAY_TASK_ID on $(hostname -s)," \
    "after ${SLURM_RESTART_COUNT:-0} requeues, cache $cache"
  # exec: the signals of a cancel, preemption or time limit reach sortlast, which stops its
  # children and keeps every finished point; its exit status is the task's
  exec "$sortlast" sweep "$sweep" --shard "$k/$shards" --out "$(shard_file "$k")" --resume \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --cache-dir "$cache"
}

run_merge() {  # results
  load_state "$1"
  read_task_states
  local files=() k
  # the dependency says the tasks ended; only the files say every point is there
  check_shards 0 >&2
  local missing=$incomplete${pending:+${incomplete:+,}$pending}
  if [[ -n $missing ]]; then
    echo "$prog: not merged: incomplete shards (array tasks $missing). Run them again (each continues its file):" >&2
    echo "  $(rerun_command "$missing")" >&2
    exit 1
  fi
  for ((k = 1; k <= shards; k++)); do files+=("$(shard_file "$k")"); done
  "$sortlast" merge --out "$results/$name.jsonl" "${files[@]}"
}

# ---- from the command line

# sbatch with this sweep's options; prints the job id
submit_job() {
  local id
  # shellcheck disable=SC2086  # sbatch_args: options, word-split on purpose
  id=$(sbatch --parsable $sbatch_args "$@") || die "sbatch failed: sbatch $sbatch_args $*"
  echo "${id%%;*}"  # --parsable prints "id" or "id;cluster"
}

# The array of the given tasks ("0-7", "1,3") and a merge after it (and after `after`).
submit_shards() {  # tasks merge_dependency
  local tasks=$1 dependency=$2 array
  array=$(submit_job --array="$tasks" --job-name="$name" \
    --output="$results/logs/$name-%A_%a.out" "$script" --task "$results")
  array_jobs+=${array_jobs:+ }$array
  save_state
  merge_job=$(submit_job --dependency="afterok:$array${dependency:+,$dependency}" \
    --job-name="$name-merge" --output="$results/logs/$name-merge-%j.out" "$script" --merge "$results")
  save_state
  note "array job $array: tasks $tasks (task K-1 runs shard K/$shards), logs in $results/logs"
  note "merge job $merge_job: runs once they succeed${dependency:+ and the earlier tasks ended}, writes $results/$name.jsonl"
}

# This script's own path, for the jobs and the commands it prints. Under sbatch, $0 is
# slurmd's copy of it, gone with the job; the job's Command names the original.
script_path() {
  local cmd
  if [[ -n ${SLURM_JOB_ID:-} ]] && cmd=$(scontrol -o show job "$SLURM_JOB_ID" 2>/dev/null |
    grep -o 'Command=[^ ]*' | cut -d= -f2-) && [[ -f $cmd ]]; then
    realpath "$cmd"
  else
    realpath "$0"
  fi
}

check_shards_arg() {  # N
  [[ $1 =~ ^[1-9][0-9]*$ ]] || die "N: expected a positive number of shards, got '$1'"
}

cmd_submit() {  # sweep shards
  [[ -f $1 ]] || die "$1: no such sweep file"
  check_shards_arg "$2"
  command -v sbatch >/dev/null || die "sbatch not found: run this where Slurm's commands are"
  sweep=$(realpath "$1") shards=$2 name=$(basename "$sweep" .toml)
  results=$(results_for "$sweep")
  sortlast=$(command -v "${SORTLAST:-sortlast}") || die "${SORTLAST:-sortlast}: not found (set SORTLAST)"
  sortlast=$(realpath "$sortlast")
  # a relative cache is the submitter's; an absolute one is kept as written (a node-local
  # path must not be resolved through this machine's symbolic links)
  cache=${SORTLAST_CACHE_DIR:-$results/cache}
  [[ $cache == /* ]] || cache=$PWD/$cache
  script=$(script_path)
  sbatch_args=${SORTLAST_SBATCH_ARGS:-}
  if [[ -f $results/$state_name ]]; then
    # a second submission into the same folder resumes every shard, but must not race jobs of
    # the first one on the same files
    local j
    # shellcheck disable=SC1090
    for j in $(. "$results/$state_name" && echo "$array_jobs $merge_job"); do
      if active "$(job_state "$j")"; then
        die "$results: job $j of an earlier submission is still queued or running (scancel it, or use --rerun)"
      fi
    done
  fi
  if compgen -G "$results/$name-*of$shards.jsonl" >/dev/null; then
    note "$results holds shard files already: the shards continue them (if the sweep file or the program changed since, every task fails saying so: remove them first)"
  fi
  mkdir -p "$results/logs"
  array_jobs="" merge_job=""
  save_state
  submit_shards "0-$((shards - 1))" ""
  note "results in $results; cache $cache"
  note "progress: squeue -j ${array_jobs##* },$merge_job; per shard: SORTLAST_RESULTS=$results $script --status $sweep $shards"
  note "a failed shard leaves the merge pending (DependencyNeverSatisfied); then: $(rerun_command 'TASK[,TASK...]')"
}

# The results folder of SWEEP, checked to hold this sweep split in N.
open_results() {  # sweep shards
  check_shards_arg "$2"
  local want
  want=$(realpath -m "$1")
  load_state "$(results_for "$1")"
  [[ $sweep == "$want" ]] || die "$results holds $sweep, not $want (set SORTLAST_RESULTS)"
  [[ $shards == "$2" ]] || die "$results holds $sweep in $shards shards, not $2"
}

cmd_status() {  # sweep shards
  open_results "$1" "$2"
  read_task_states
  check_shards 1
  local s reason
  s=$(job_state "$merge_job")
  if [[ -n $s ]]; then
    reason=$(scontrol -o show job "$merge_job" 2>/dev/null | grep -o ' Reason=[^ ]*' | cut -d= -f2) || true
    [[ $reason == None ]] && reason=""
    echo "merge job $merge_job: $s${reason:+ ($reason)}"
  fi
  if [[ -s $results/$name.jsonl ]]; then
    echo "merged: $results/$name.jsonl, $(($(wc -l <"$results/$name.jsonl") - 1)) points"
  else
    echo "merged: not yet ($results/$name.jsonl)"
  fi
  [[ -z $incomplete ]] || echo "rerun: $(rerun_command "$incomplete")"
}

cmd_rerun() {  # sweep shards [tasks]
  open_results "$1" "$2"
  [[ -z ${SORTLAST_SBATCH_ARGS+set} ]] || sbatch_args=$SORTLAST_SBATCH_ARGS
  read_task_states
  check_shards 0
  local tasks=${3:-$incomplete} t s after="" j
  [[ -n $tasks ]] || die "nothing to rerun: every shard is complete${pending:+ or still queued (tasks $pending)}"
  [[ $tasks =~ ^[0-9]+(,[0-9]+)*$ ]] || die "TASK,...: expected task numbers like 1,3, got '$tasks'"
  for t in ${tasks//,/ }; do
    ((t < shards)) || die "task $t: the array has tasks 0-$((shards - 1))"
    # two tasks appending to one shard file would damage it
    s=${task_state[$t]:-}
    ! active "$s" || die "task $t is $s: let it end (or scancel it) before running it again"
  done
  s=$(job_state "$merge_job")
  [[ $s != RUNNING && $s != COMPLETING ]] || die "merge job $merge_job is running; let it end first"
  if active "$s"; then
    scancel "$merge_job"
    note "cancelled merge job $merge_job (it waited on the failed tasks)"
  fi
  # tasks of the earlier arrays still to run: the new merge also waits for them to end
  for j in $array_jobs; do
    if [[ -n ${active_arrays[$j]:-} ]]; then after=${after:+$after,}afterany:$j; fi
  done
  submit_shards "$tasks" "$after"
}

case ${1:-} in
  --task) [[ $# -eq 2 ]] || usage; run_task "$2" ;;
  --merge) [[ $# -eq 2 ]] || usage; run_merge "$2" ;;
  --status) [[ $# -eq 3 ]] || usage; cmd_status "$2" "$3" ;;
  --rerun) [[ $# -eq 3 || $# -eq 4 ]] || usage; cmd_rerun "$2" "$3" "${4:-}" ;;
  -h | --help) sed -n '2,/^#SBATCH/{/^#SBATCH/d;s/^# \{0,1\}//p}' "$0"; exit 0 ;;
  -*) usage ;;
  *) [[ $# -eq 2 ]] || usage; cmd_submit "$1" "$2" ;;
esac
