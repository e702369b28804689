#!/usr/bin/env bash
# A prediction checked against a real run, with nothing fitted to the run (docs/validation.md):
#   1. `sortlast calibrate-host` measures this host's per-operation compute costs with the real
#      kernels, on each scenario's scene;
#   2. `sortlast-mpi --ping-pong` measures the MPI network between two ranks (latency, bandwidth)
#      and writes it as a platform file, with the library's eager limit; once more with
#      --cold-buffers, for a second prediction that shows how much the buffers' caching matters;
#   3. `sortlast run` predicts every method's breakdown at n = NP on that machine;
#   4. `mpirun -np NP sortlast-mpi --warmup 2` measures it (REPS runs, the median taken), each
#      case's frame after two untimed ones: the steady frame the simulator models;
#   5. tools/validation_table.py compares them part by part.
#
# Usage: tools/validate-mpi.sh NP [HOSTFILE]   (from the source tree, after the release build)
#   NP        ranks (n of every case; the scenarios' binary-swap methods need a power of two,
#             the others run at any NP: set SCENARIOS to ones whose methods accept it)
#   HOSTFILE  an mpirun hostfile for a cluster (default: every rank on this host)
# Environment: SCENARIOS (default: ci-mpi, validation-512, validation-1024), REPS (3),
#   OUT (results/validation-np$NP), BUILD (build), MPIRUN_ARGS (extra mpirun options).
# Takes about 90 s at NP = 2 on a 2-core machine. On a cluster, run it on a compute node (inside
# an allocation): calibrate-host measures the host it runs on, which should be one like the ranks'.
set -euo pipefail
np=${1:?usage: tools/validate-mpi.sh NP [HOSTFILE]}
hostfile=${2:-}
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$here/build}
out=${OUT:-$here/results/validation-np$np}
reps=${REPS:-3}
read -r -a scenarios <<< "${SCENARIOS:-scenarios/ci-mpi.toml scenarios/validation-512.toml scenarios/validation-1024.toml}"
mkdir -p "$out"

mpirun_args=(-np "$np")
[ "$(id -u)" -eq 0 ] && mpirun_args+=(--allow-run-as-root)
[ -n "$hostfile" ] && mpirun_args+=(--hostfile "$hostfile")
read -r -a extra <<< "${MPIRUN_ARGS:-}"
mpirun_args+=("${extra[@]}")

# the library's eager limit (Open MPI's shared-memory BTL on one host; the TCP BTL's across
# hosts), for the platform file's [mpi]
if [ -z "$hostfile" ]; then param=btl_vader_eager_limit; btl=vader; else param=btl_tcp_eager_limit; btl=tcp; fi
eager=$(ompi_info --param btl "$btl" --level 9 2>/dev/null |
        sed -n "s/.*\"$param\" (current value: \"\([0-9]*\)\".*/\1/p" | head -1)
eager=${eager:-4096}

echo "== network: ping-pong between ranks 0 and 1 (eager limit $eager B, $param)"
mpirun "${mpirun_args[@]}" "$build/sortlast-mpi" --ping-pong "$out/network.toml" --eager-threshold "$eager"
echo "== network, cold buffers: the same over a 256 MiB pool (a sensitivity, not the prediction)"
mpirun "${mpirun_args[@]}" "$build/sortlast-mpi" --ping-pong "$out/network-cold.toml" \
  --eager-threshold "$eager" --cold-buffers

for scenario in "${scenarios[@]}"; do
  name=$(basename "$scenario" .toml)
  # the scenario at n = NP (everything else as written)
  sed -E "s/^n = \[[^]]*\]/n = [$np]/" "$here/$scenario" > "$out/$name-np$np.toml"
  # calibrate-host composites with binary swap: at the largest power of two <= NP, so each
  # processor's share of the screen is the run's or close to it
  p2=1; while [ $((p2 * 2)) -le "$np" ]; do p2=$((p2 * 2)); done
  [ "$p2" -ge 2 ] || p2=2
  echo "== $name: this host's compute costs (calibrate-host at n = $p2)"
  "$build/sortlast" calibrate-host --scenario "$out/$name-np$np.toml" --n "$p2" --reps 5 --out "$out/$name-host.toml"
  echo "== $name: predicted (sortlast run, measured network and host costs)"
  "$build/sortlast" run "$out/$name-np$np.toml" --platform "$out/network.toml" \
    --costs "$out/$name-host.toml" --out "$out/$name-predicted.json" > /dev/null
  "$build/sortlast" run "$out/$name-np$np.toml" --platform "$out/network-cold.toml" \
    --costs "$out/$name-host.toml" --out "$out/$name-predicted-cold.json" > /dev/null
  for r in $(seq 1 "$reps"); do
    echo "== $name: measured, run $r of $reps (mpirun -np $np sortlast-mpi)"
    mpirun "${mpirun_args[@]}" "$build/sortlast-mpi" "$out/$name-np$np.toml" --quiet --warmup 2 \
      --out "$out/$name-measured-$r.json"
  done
done
python3 "$here/tools/validation_table.py" "$out" "${scenarios[@]}" | tee "$out/validation.md"
