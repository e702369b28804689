#!/usr/bin/env bash
# Quick-start command (1): set up, build, and run the main job.
# Until the simulator lands (issue 4) the main job is the kernel demo: the seven methods on a
# synthetic scene, composited in process and checked against the serial reference.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake -S . -B build
cmake --build build -j"${JOBS:-2}"
build/sortlast demo
