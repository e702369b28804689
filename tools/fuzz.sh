#!/usr/bin/env bash
# Long libFuzzer runs of every target in tests/fuzz (or those named), one after another, and a
# table of executions, speed, corpus growth and crashes. Needs the sanitizer build that
# tools/test.sh makes (clang, -DSORTLAST_FUZZ=ON) in $BUILD (default build-asan).
#   tools/fuzz.sh [SECONDS_PER_TARGET (default 300)] [TARGET ...]
# Env: BUILD, OUT (default fuzz-out/: logs, grown corpora, crash artifacts), RUNS (instead of a
# time budget: -runs=RUNS), JOBS (parallel targets, default 1).
# Exits 1 if any target crashed, leaked, hit UB or ran out of memory or time.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
shift || true
build=${BUILD:-build-asan}
out=${OUT:-fuzz-out}
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(wire volume subimages scenario platform calibration sweep reference trace case_result results)
fi
mkdir -p "$out"
# the readers take paths: inputs are written as files, to memory where there is a tmpfs
[ -d /dev/shm ] && [ -w /dev/shm ] && export TMPDIR=/dev/shm
budget="-max_total_time=$seconds"
[ -n "${RUNS:-}" ] && budget="-runs=$RUNS"

run_one() {
  local t=$1 bin="$build/tests/fuzz/fuzz_$1"
  [ -x "$bin" ] || { echo "$t: $bin not built (configure with clang and -DSORTLAST_FUZZ=ON)"; return 1; }
  mkdir -p "$out/corpus-$t"
  local rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$bin" "$budget" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$out/$t-" "$out/corpus-$t" "tests/fuzz/corpus/$t" > "$out/$t.log" 2>&1 || rc=$?
  echo "$rc" > "$out/$t.rc"
}

export -f run_one
export build out budget
printf '%s\n' "${targets[@]}" | xargs -P "${JOBS:-1}" -I{} bash -c 'run_one {}' || true # the table says

status=0
printf '%-12s %12s %9s %8s %s\n' target executions "exec/s" corpus result
for t in "${targets[@]}"; do
  log="$out/$t.log"
  execs=$(grep -oE 'stat::number_of_executed_units: +[0-9]+' "$log" | grep -o '[0-9]*$' || echo "?")
  speed=$(grep -oE 'stat::average_exec_per_sec: +[0-9]+' "$log" | grep -o '[0-9]*$' || echo "?")
  corpus=$(find "$out/corpus-$t" -type f | wc -l)
  rc=$(cat "$out/$t.rc" 2>/dev/null || echo 1)
  result="ok"
  if [ "$rc" != 0 ]; then
    result="FAILED (exit $rc): $(grep -m1 -E 'ERROR|SUMMARY|runtime error|out-of-memory|timeout' "$log" || echo "see $log")"
    status=1
  fi
  printf '%-12s %12s %9s %8s %s\n' "$t" "$execs" "$speed" "$corpus" "$result"
done
exit $status
