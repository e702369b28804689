#!/usr/bin/env bash
# Quick-start command (1): set up, build, and run the main job: reproduce the study's Table 2
# (textured belly, 512 x 512, 12 views, n = 64, Myrinet-2000, all seven methods) and print it
# beside the paper's, with the relative error of every cell and the held-out error.
# First run on a fresh 2-core machine: packages about 1 minute, the build about 3 minutes, then
# table2 about 75 s (volume, 12 renders, 84 cases recorded live); later runs replay the cached
# subimages and work traces in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
cmake --preset release  # CMakePresets.json: Release into build/
cmake --build --preset release -j"${JOBS:-2}" --target sortlast  # the program only (tools/test.sh builds the tests)
# --png: the Table 2 figures, drawn by a Python with matplotlib (Debian's python3-matplotlib)
build/sortlast table2 --jobs "${JOBS:-2}" --png results
echo "figures: $(pwd)/results/table2.png (our breakdown beside the paper's), $(pwd)/results/fig9-table2.png"
