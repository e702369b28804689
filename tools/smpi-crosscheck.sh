#!/usr/bin/env bash
# The SMPI cross-check: the MPI program (mpi/, built for SMPI as build/sortlast-smpi) run by
# smpirun on the scenario's machine written as SimGrid XML, beside the S4U simulator
# (`sortlast run`) on the same scenario. Both charge compute with the same cost model (SMPI's
# host benchmarking off); the network is CM02 on the same <cluster>. Prints both breakdowns,
# their differences and the wall time per simulated frame of each, measured here, one after
# the other.
#
#   tools/smpi-crosscheck.sh [SCENARIO.toml]      (default: scenarios/table2.toml, n = 64)
#   env: BUILD (default build/), OUT (default results/), NP (default: the scenario's largest n),
#        SMPI_FLAGS: more smpirun options (e.g. --cfg=smpi/send-is-detached-thresh:0),
#        CHECK=1: fail unless bytes per round, T_cpy and T_cal agree (the CTest mpi.smpi_crosscheck)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
scenario=$(realpath "${1:-$root/scenarios/table2.toml}")
out=${OUT:-results}
name=$(basename "$scenario" .toml)
mkdir -p "$out"
for program in "$build/sortlast" "$build/sortlast-smpi"; do
  [ -e "$program" ] || { echo "smpi-crosscheck: $program is not built" >&2; exit 1; }
done
command -v smpirun > /dev/null || { echo "smpi-crosscheck: smpirun not found (libsimgrid-dev)" >&2; exit 1; }
tmp=$(mktemp -d)
seconds_since() { # wall seconds since a `date +%s%N` reading, to the millisecond
  local ms=$((($(date +%s%N) - $1) / 1000000))
  printf '%d.%03d' $((ms / 1000)) $((ms % 1000))
}
trap 'rm -rf "$tmp"' EXIT

"$build/sortlast" platform-xml --scenario "$scenario" --out "$tmp/platform.xml"
nodes=$(sed -n 's/.*radical="0-\([0-9]*\)".*/\1/p' "$tmp/platform.xml")
np=${NP:-$((nodes + 1))}
for ((i = 0; i < np; ++i)); do echo "node-$i"; done > "$tmp/hosts"

s4u="$out/$name-s4u.json"
smpi="$out/$name-smpi.json"
rm -f "$smpi"
echo "== S4U simulator: sortlast run $scenario"
"$build/sortlast" run "$scenario" --out "$s4u" > "$tmp/s4u.log"
# the cached traces are what the S4U run replays; a second run measures replay alone
start=$(date +%s%N)
"$build/sortlast" run "$scenario" --out "$s4u" > "$tmp/s4u.log"
s4u_wall=$(seconds_since "$start")

echo "== SMPI: smpirun -np $np build/sortlast-smpi $scenario"
start=$(date +%s%N)
# smpirun exits 0 even when a rank calls MPI_Abort: success is the results file
TMPDIR=$tmp smpirun -platform "$tmp/platform.xml" -hostfile "$tmp/hosts" -np "$np" \
  --cfg=smpi/simulate-computation:no --cfg=smpi/wtime:0 --cfg=smpi/coll-selector:ompi \
  --cfg=network/model:CM02 --cfg=network/crosstraffic:1 --cfg=surf/precision:1e-15 \
  --log=root.thres:warning --log=smpi_config.thres:warning ${SMPI_FLAGS:-} \
  "$build/sortlast-smpi" "$scenario" --quiet --out "$smpi" 2> "$tmp/smpi.err" || true
smpi_wall=$(seconds_since "$start")
if [ ! -s "$smpi" ]; then
  echo "smpi-crosscheck: smpirun wrote no results; its errors:" >&2
  cat "$tmp/smpi.err" >&2
  exit 1
fi
/usr/bin/python3 "$root/tools/smpi_compare.py" "$s4u" "$smpi" --s4u-wall "$s4u_wall" \
  --smpi-wall "$smpi_wall" ${CHECK:+--check}
