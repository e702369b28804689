#!/usr/bin/env bash
# Progress while a volume is built and a view rendered (issue 30): on a terminal, the phase
# and its percent on stderr; in a pipe or a log, nothing of it. The terminal is util-linux's
# `script` (a pseudo-terminal); skipped (77) without it.
#   check_progress_tty.sh SORTLAST SCENARIO WORK_DIR
set -euo pipefail
sortlast=$1 scenario=$2 work=$3
command -v script >/dev/null || { echo "SKIPPED: no script(1) (util-linux)"; exit 77; }
rm -rf "$work" && mkdir -p "$work"
export SORTLAST_CACHE_DIR=$work/cache
script -qec "'$sortlast' render '$scenario' --n 8 --png '$work/tty.png'" "$work/tty.log" >/dev/null
for phase in "building phantom belly-v3 (128 x 128 x 182): 100 %" "rendering view 0 at n = 8: 100 %"; do
  grep -qF "$phase" "$work/tty.log" || { echo "FAILED: no '$phase' on the terminal"; cat -v "$work/tty.log"; exit 1; }
done
rm -rf "$work/cache" # rendered again, now into a pipe
"$sortlast" render "$scenario" --n 8 --png "$work/pipe.png" 2>"$work/pipe.err" >/dev/null
if grep -q "building phantom\|rendering view" "$work/pipe.err"; then
  echo "FAILED: progress written to a pipe"; cat "$work/pipe.err"; exit 1
fi
cmp -s "$work/tty.png" "$work/pipe.png" || { echo "FAILED: the images differ"; exit 1; }
echo "progress: on the terminal, not in the pipe"
