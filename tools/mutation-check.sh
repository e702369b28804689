#!/usr/bin/env bash
# Mutation check: does the test suite catch deliberate, realistic bugs?
#
# For each patch in tests/mutations/*.patch: apply it to the source tree (git apply), rebuild the
# test binaries and the program incrementally, run the CTest `unit` label, record which tests
# fail, and revert the patch (git apply -R; also on Ctrl-C or error). Prints a table
# `mutation | tests that fail` and exits 1 if some mutation is caught by no test, 2 on a usage
# or set-up error (a patch that does not apply, a test failing before any mutation).
#
#   tools/mutation-check.sh [--build-dir DIR] [--jobs N] [--no-baseline] [--markdown FILE]
#                           [PATCH...]
#
# The build directory must be configured already (README's build). The source tree must not
# have uncommitted changes in the files the patches touch. Slow (a rebuild and the unit tests
# per mutation, about 3-6 minutes each on 2 cores): not part of CTest. docs/mutation-check.md
# holds the last run's table.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
jobs=2
baseline=1
markdown=""
patches=()
while [ $# -gt 0 ]; do
  case "$1" in
  --build-dir) build=$(cd "$2" && pwd); shift 2 ;;
  --jobs) jobs=$2; shift 2 ;;
  --no-baseline) baseline=0; shift ;;
  --markdown) markdown=$2; shift 2 ;;
  -h | --help) sed -n '2,16p' "$0"; exit 0 ;;
  -*) echo "mutation-check: unknown option $1" >&2; exit 2 ;;
  *) patches+=("$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"); shift ;;
  esac
done
if [ ${#patches[@]} -eq 0 ]; then
  for p in "$here"/tests/mutations/*.patch; do patches+=("$p"); done
fi
[ -f "$build/CMakeCache.txt" ] || { echo "mutation-check: $build is not a configured build directory" >&2; exit 2; }
cd "$here"

log_dir="$build/mutation-check"
mkdir -p "$log_dir"
targets=(sortlast sortlast-tests sortlast-sim-tests)

build_targets() { # $1: log file
  cmake --build "$build" -j"$jobs" --target "${targets[@]}" >"$1" 2>&1
}
# Runs the unit label; prints the names of the failing tests, one a line, sorted.
failing_tests() { # $1: log file
  rm -f "$build/Testing/Temporary/LastTestsFailed.log"
  ctest --test-dir "$build" -L unit -j"$jobs" --timeout 900 >"$1" 2>&1 || true
  if [ -f "$build/Testing/Temporary/LastTestsFailed.log" ]; then
    sed 's/^[0-9]*://' "$build/Testing/Temporary/LastTestsFailed.log" | sort
  fi
  grep -q "tests passed\|tests failed" "$1" || { echo "mutation-check: ctest ran no test (see $1)" >&2; return 2; }
}

applied=""
revert() {
  if [ -n "$applied" ]; then
    git apply -R "$applied" && echo "mutation-check: reverted $(basename "$applied")" >&2
    applied=""
  fi
}
trap revert EXIT INT TERM

for p in "${patches[@]}"; do
  git apply --check "$p" 2>/dev/null || { echo "mutation-check: $p does not apply to this tree" >&2; exit 2; }
done

if [ "$baseline" = 1 ]; then
  echo "mutation-check: baseline (no mutation): building and running the unit tests" >&2
  build_targets "$log_dir/baseline.build.log" || { echo "mutation-check: the unmutated build fails (see $log_dir/baseline.build.log)" >&2; exit 2; }
  base_failures=$(failing_tests "$log_dir/baseline.test.log")
  if [ -n "$base_failures" ]; then
    echo "mutation-check: unit tests fail before any mutation:" >&2
    echo "$base_failures" >&2
    exit 2
  fi
fi

declare -A caught
uncaught=0
for p in "${patches[@]}"; do
  name=$(basename "$p" .patch)
  echo "mutation-check: $name: applying, building, running the unit tests" >&2
  git apply "$p"
  applied="$p"
  if ! build_targets "$log_dir/$name.build.log"; then
    caught[$name]="(does not build: see $log_dir/$name.build.log)"
  else
    fails=$(failing_tests "$log_dir/$name.test.log")
    caught[$name]=$(echo "$fails" | paste -sd ';' | sed 's/;/; /g')
  fi
  revert
  if [ -z "${caught[$name]}" ]; then uncaught=$((uncaught + 1)); caught[$name]="NONE"; fi
  echo "mutation-check: $name: ${caught[$name]}" >&2
done

# leave the build directory as the unmutated sources build it
build_targets "$log_dir/restore.build.log" || echo "mutation-check: rebuilding the unmutated tree failed (see $log_dir/restore.build.log)" >&2

table=$(
  echo "| mutation | tests that fail |"
  echo "| --- | --- |"
  for p in "${patches[@]}"; do
    name=$(basename "$p" .patch)
    echo "| $name | ${caught[$name]} |"
  done
)
echo "$table"
[ -z "$markdown" ] || echo "$table" >"$markdown"
if [ "$uncaught" -gt 0 ]; then
  echo "mutation-check: $uncaught mutation(s) caught by no test" >&2
  exit 1
fi
