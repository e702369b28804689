#!/usr/bin/env bash
# The style and layering checks, fast (tools/test.sh runs this before the long passes):
#   1. clang-format: every tracked C++ file is formatted (.clang-format); prints the files that
#      are not (fix: clang-format -i FILE).
#   2. layering: each library includes only the layers below it (docs/architecture.md):
#      kernels/ no sim/, tools/ or SimGrid; sim/model and sim/analytic no SimGrid and nothing of
#      sim/simgrid or tools/; tools/store and tools/study no SimGrid, sim/simgrid or the tools
#      layers above them (the MPI backend links them without SimGrid).
#   3. clang-tidy (.clang-tidy's checks, warnings as errors) on the C++ files changed since
#      LINT_BASE (default: the previous commit), with the per-file compile database of the
#      `lint` preset (build-lint/, configured here each time, no build: the release and
#      asan-fuzz builds are unity builds, whose databases list the merged sources, not the
#      files). A changed file that no target compiles fails the step.
# Exits non-zero on the first check that fails.
set -euo pipefail
cd "$(dirname "$0")/.."

# The tracked files of the given pathspecs that exist in the work tree (a file deleted but not
# yet committed is still tracked).
tracked_files() { git ls-files "$@" | while read -r f; do [ -f "$f" ] && echo "$f"; done || true; }

echo "lint: clang-format"
command -v clang-format >/dev/null || { echo "lint: clang-format not found (tools/setup.sh installs it)" >&2; exit 1; }
mapfile -t sources < <(tracked_files '*.cpp' '*.hpp')
unformatted=$(clang-format --dry-run "${sources[@]}" 2>&1 | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: warning:.*/\1/p' | sort -u)
if [ -n "$unformatted" ]; then
  echo "lint: not clang-formatted (clang-format -i FILE):" >&2
  echo "$unformatted" >&2
  exit 1
fi

echo "lint: layering"
layer_violations() { # folder, forbidden include pattern (extended regex)
  tracked_files "$1" | grep -E '\.(cpp|hpp|def)$' | xargs -r grep -HnE "^#include [<\"]($2)" || true
}
bad=$(
  layer_violations kernels 'sim/|tools/|simgrid/|mpi'
  layer_violations sim/model 'sim/simgrid/|sim/analytic/|tools/|simgrid/|mpi'
  layer_violations sim/analytic 'sim/simgrid/|tools/|simgrid/|mpi'
  layer_violations tools/store 'sim/|tools/(study|run|calibrate|accuracy|sortlast)/|simgrid/'
  layer_violations tools/study 'sim/simgrid/|sim/analytic/|tools/(run|calibrate|accuracy|sortlast)/|simgrid/'
)
if [ -n "$bad" ]; then
  echo "lint: includes across the layers (docs/architecture.md):" >&2
  echo "$bad" >&2
  exit 1
fi

base=${LINT_BASE:-HEAD~1}
command -v clang-tidy >/dev/null || { echo "lint: clang-tidy not found (tools/setup.sh installs it)" >&2; exit 1; }
db=${LINT_BUILD:-build-lint}/compile_commands.json
# configured every time (a few seconds, no build): a source file added since stays in the list
[ -n "${LINT_BUILD:-}" ] || cmake --preset lint >/dev/null
[ -f "$db" ] || { echo "lint: no $db" >&2; exit 1; }
mapfile -t changed < <(git diff --name-only --diff-filter=AM "$base" -- '*.cpp' 2>/dev/null || true)
if [ "${#changed[@]}" -eq 0 ]; then
  echo "lint: clang-tidy: no C++ file changed since $base"
  exit 0
fi
# about 10 s a file on 2 cores: a sweeping change (a reformat, a move) is checked by asking
max=${LINT_TIDY_MAX:-25}
if [ "${#changed[@]}" -gt "$max" ]; then
  echo "lint: clang-tidy skipped: ${#changed[@]} C++ files changed since $base, more than $max" \
    "(LINT_TIDY_MAX=${#changed[@]} tools/lint.sh checks them all)"
  exit 0
fi
# clang does not know GCC's -fno-gnu-unique (CMakeLists.txt): a copy of the database without it
tidy_dir=$(mktemp -d)
trap 'rm -rf "$tidy_dir"' EXIT
python3 - "$db" "$tidy_dir/compile_commands.json" <<'PY'
import json, sys
entries = json.load(open(sys.argv[1]))
for e in entries:
    e["command"] = e["command"].replace(" -fno-gnu-unique", "")
json.dump(entries, open(sys.argv[2], "w"))
PY
echo "lint: clang-tidy on ${#changed[@]} file(s) changed since $base"
in_db=()
for f in "${changed[@]}"; do
  if grep -q "\"file\": \"$PWD/$f\"" "$tidy_dir/compile_commands.json"; then
    in_db+=("$f")
  elif [[ $f != tests/fuzz/* ]]; then # the fuzz targets are configured by the asan-fuzz preset only
    echo "lint: $f is not in $db (a source no target compiles?)" >&2
    exit 1
  fi
done
[ "${#in_db[@]}" -eq 0 ] && exit 0
# (without clang-tidy's "N warnings generated." lines: those are the headers' suppressed ones)
set +e
clang-tidy -p "$tidy_dir" --quiet --warnings-as-errors='*' "${in_db[@]}" 2>&1 |
  grep -v ' warnings\? generated\.$'
status=${PIPESTATUS[0]}
set -e
[ "$status" -eq 0 ] && echo "lint: clang-tidy: quiet"
exit "$status"
