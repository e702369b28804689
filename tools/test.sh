#!/usr/bin/env bash
# Quick-start command (2): set up, check style, build, and run the whole test suite.
#   1. installs the Debian packages (tools/setup.sh),
#   2. runs tools/lint.sh: clang-format, the layering of the includes, and clang-tidy on the
#      files changed since the previous commit; it fails fast, before the long passes,
#   3. configures and builds the `release` preset (CMakePresets.json: a unity build, 45 % less
#      compile time on 2 cores) into build/ and runs every CTest test (labels: unit, scenario,
#      heavy, mpi, realdata, slurm: a throw-away one-node Slurm on this machine),
#   4. builds the `asan-fuzz` preset (clang, AddressSanitizer + UBSan at -O1, the libFuzzer
#      targets; no benchmarks, no MPI backend: their tests are not in this pass) into
#      build-asan/, and runs the `unit` tests and every fuzz target for a fixed budget (label
#      `fuzz`, tests/fuzz/README.md).
# Exits non-zero on the first failure. .ci/run runs exactly this script.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}

tools/setup.sh
tools/lint.sh
cmake --preset release
cmake --build --preset release -j"$jobs"
ctest --preset release -j"$jobs"

cmake --preset asan-fuzz
cmake --build --preset asan-fuzz -j"$jobs"
ctest --preset asan-fuzz -j"$jobs"
