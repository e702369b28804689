#!/usr/bin/env bash
# Quick-start command (2): set up, build, and run the whole test suite.
#   1. installs the Debian packages (tools/setup.sh),
#   2. builds Release into build/ and runs every CTest test (labels: unit, scenario, heavy, mpi,
#      realdata),
#   3. builds again with clang, AddressSanitizer + UBSan (-O1) and the libFuzzer targets into
#      build-asan/ (no benchmarks, no MPI backend: their tests are not in this pass), and runs the
#      `unit` tests and every fuzz target for a fixed budget (label `fuzz`, tests/fuzz/README.md).
# Exits non-zero on the first failure. .ci/run runs exactly this script.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}

tools/setup.sh

cmake -S . -B build
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

# (the compiler on the command line: a build-asan configured with GCC before is reconfigured)
cmake -S . -B build-asan -DCMAKE_CXX_COMPILER=clang++ -DSORTLAST_FUZZ=ON \
  -DSORTLAST_BUILD_BENCH=OFF -DSORTLAST_MPI=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -L "unit|fuzz"
