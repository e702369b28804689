#!/usr/bin/env bash
# Quick-start command (2): set up, check style, build, and run the whole test suite.
#   1. installs the Debian packages (tools/setup.sh),
#   2. configures the `release` preset (CMakePresets.json) into build/, then runs
#      tools/lint.sh: clang-format, the layering of the includes, and clang-tidy on the files
#      changed since the previous commit; it fails fast, before the long passes,
#   3. builds build/ and runs every CTest test (labels: unit, scenario, heavy, mpi, realdata),
#   4. builds the `asan-fuzz` preset (clang, AddressSanitizer + UBSan at -O1, the libFuzzer
#      targets; no benchmarks, no MPI backend: their tests are not in this pass) into
#      build-asan/, and runs the `unit` tests and every fuzz target for a fixed budget (label
#      `fuzz`, tests/fuzz/README.md).
# Exits non-zero on the first failure. .ci/run runs exactly this script.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}

tools/setup.sh
cmake --preset release # configure first: the lint step's clang-tidy reads its compile database
tools/lint.sh
cmake --build --preset release -j"$jobs"
ctest --preset release -j"$jobs"

cmake --preset asan-fuzz
cmake --build --preset asan-fuzz -j"$jobs"
ctest --preset asan-fuzz -j"$jobs"
