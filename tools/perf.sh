#!/usr/bin/env bash
# Regenerates every figure of docs/performance.md in one run, with its baselines measured in
# the same run, then rewrites the page's generated tables (tools/perf_report.py) and
# docs/figures/scaling.png.
#
#   tools/perf.sh [--out DIR] [--cache-dir DIR] [--skip STEP,...] [--no-page]
#
# Steps (each writes DIR/<step>.*): machine, kernels, vectorize, render, scaling, frame1024,
# replay, sweep, smpi, profiles. --skip leaves steps out (their old files in DIR are used by the page if
# present). Needs a Release build in build/ (cmake --build build), GNU time, jq and linux-perf
# (tools/setup.sh installs them). About 12 minutes on 2 cores with an empty cache.
set -euo pipefail
die() { echo "perf.sh: $*" >&2; exit 1; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=$root/results/perf cache=/tmp/sortlast-perf-cache skip='' page=1
while (($#)); do
  case $1 in
    --out) out=$2; shift 2 ;;
    --cache-dir) cache=$2; shift 2 ;;
    --skip) skip=$2; shift 2 ;;
    --no-page) page=0; shift ;;
    *) die "unknown option $1" ;;
  esac
done
bin=$root/build/sortlast bench=$root/build/sortlast-bench
[[ -x $bin && -x $bench ]] || die "build first: cmake --build $root/build -j2 (needs $bin and $bench)"
mkdir -p "$out" "$cache"
# the temporary scenarios sit beside the originals (relative platform names): removed on any exit
frame_sc=$root/scenarios/.perf-frame-$$.toml
trap 'rm -f "$frame_sc"' EXIT
: >"$out/steps-run.txt"
wanted() {
  [[ ,$skip, != *,$1,* ]] || return 1
  echo "$1" >>"$out/steps-run.txt" # the page marks blocks of steps not run as older
}
t_start=$SECONDS
step() { echo "== $1 ($((SECONDS - t_start)) s)" >&2; }

if wanted machine; then
  step machine
  l3_sysfs=$(cat /sys/devices/system/cpu/cpu0/cache/index3/size 2>/dev/null || echo "?")
  jq -n --arg date "$(date -u +%Y-%m-%dT%H:%M:%SZ)" \
    --arg commit "$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)" \
    --arg cpu "$(lscpu | sed -nE 's/^Model name: *//p' | head -1)" \
    --argjson cores "$(nproc)" \
    --arg mem "$(free -g | awk '/^Mem:/ {print $2 " GiB"}')" \
    --arg l1d "$(getconf LEVEL1_DCACHE_SIZE)" --arg l2 "$(getconf LEVEL2_CACHE_SIZE)" \
    --arg l3_sysconf "$(getconf LEVEL3_CACHE_SIZE)" --arg l3_sysfs "$l3_sysfs" \
    --arg lscpu_caches "$(lscpu | grep -E '^L[123]' | tr -s ' ' | paste -sd ';')" \
    --arg kernel "$(uname -r)" --arg compiler "$(c++ --version | head -1)" \
    --arg flags "$(sed -nE 's/^CMAKE_CXX_FLAGS_RELEASE:STRING=//p' "$root/build/CMakeCache.txt")" \
    '{date: $date, commit: $commit, cpu: $cpu, cores: $cores, memory: $mem,
      l1d_bytes: $l1d, l2_bytes: $l2, l3_bytes_sysconf: $l3_sysconf, l3_sysfs: $l3_sysfs,
      lscpu_caches: $lscpu_caches, kernel: $kernel, compiler: $compiler,
      release_flags: $flags}' >"$out/machine.json"
fi

if wanted kernels; then
  step "kernels (L2, L3, DRAM working sets)"
  # three repetitions, medians on the page: one DRAM run swings by 10-20 % on this VM
  "$bench" --benchmark_filter='^mem/' --benchmark_color=false --benchmark_repetitions=3 \
    --benchmark_out="$out/kernels.json" --benchmark_out_format=json >"$out/kernels.txt" 2>&1
fi

if wanted vectorize; then
  step "vectorisation report"
  # GCC's own account of the inner loops, with the Release flags: over (composite_span, inlined
  # where it is used: rle.cpp and compositor.cpp), the BR/MBR scan (bounding.cpp) and the RLE
  # encoder (rle.cpp).
  flags=$(sed -nE 's/^CMAKE_CXX_FLAGS_RELEASE:STRING=//p' "$root/build/CMakeCache.txt")
  : >"$out/vectorize.txt"
  for f in kernels/compositing/codecs/rle.cpp kernels/compositing/bounding.cpp \
    kernels/compositing/compositor.cpp; do
    # shellcheck disable=SC2086
    c++ -std=c++17 $flags -I"$root/kernels/compositing" -c "$root/$f" -o /dev/null \
      -fopt-info-vec-optimized -fopt-info-vec-missed 2>&1 |
      grep -E '^[^ ]*(over\.hpp|bounding\.cpp|rle\.cpp|compositor\.cpp):[0-9]+:[0-9]+: (optimized|missed): (loop vectorized|couldn.t vectorize loop|not vectorized: control flow)' |
      sed "s|$root/||" | sort -u >>"$out/vectorize.txt" || true
  done
fi

if wanted render; then
  step "rendering (5 scenes, 2 threads)"
  "$bench" --benchmark_filter='^render/' --benchmark_color=false \
    --benchmark_out="$out/render.json" --benchmark_out_format=json >"$out/render.txt" 2>&1
fi

if wanted scaling; then
  step "scaling (n = 2..1024, screens 256^2..4096^2; 3 methods, live and replayed)"
  "$root/bench/scaling.sh" --bin "$bin" --cache-dir "$cache/scaling" --out "$out/scaling.jsonl" \
    2>"$out/scaling.txt"
  /usr/bin/python3 "$root/tools/plot_scaling.py" "$out/scaling.jsonl" \
    "$root/docs/figures/scaling.png" --fits "$out/scaling-fits.json"
fi

# The 1024-node target: Table 2's scene on 2048^2, n = 1024, BSLMBRC; live, then replayed.
frame_scenario() {
  sed -E "/^\[scene\]/,/^\[/ s/^screen *=.*/screen = [2048, 2048]/" \
    "$root/scenarios/table2.toml" >"$frame_sc"
  echo "$frame_sc"
}
if wanted frame1024; then
  step "1024-node frame (2048^2, live and replayed)"
  "$root/bench/live_case.sh" --bin "$bin" --method BSLMBRC --n 1024 --screen 2048x2048 \
    --cache-dir "$cache/frame" >"$out/frame1024-live.json" 2>"$out/frame1024.txt"
  sc=$(frame_scenario)
  /usr/bin/time -f '%e %M' -o "$out/frame1024-replay.time" "$bin" case "$sc" --method BSLMBRC \
    --n 1024 --view 0 --cache-dir "$cache/frame" --out "$out/frame1024-replay.json" \
    >>"$out/frame1024.txt" 2>&1 || die "replayed frame failed"
  # the same replay on the reference engine (one SimGrid actor per processor)
  /usr/bin/time -f '%e %M' -o "$out/frame1024-replay-actors.time" "$bin" case "$sc" \
    --method BSLMBRC --n 1024 --view 0 --cache-dir "$cache/frame" --replay actors \
    --out "$out/frame1024-replay-actors.json" >>"$out/frame1024.txt" 2>&1 ||
    die "replayed frame (actors) failed"
fi

if wanted replay; then
  step "replay paths (Table 2: one process per group vs forked; the rungs)"
  "$root/bench/replay.sh" --bin "$bin" --cache-dir "$cache/replay" >"$out/replay.json" \
    2>"$out/replay.txt"
fi

# The what-if network sweep (637 points of 12 views, CM02 with contention), per engine; its
# cases' traces are Table 2's (the replay step above records them).
if wanted sweep; then
  step "whatif-network sweep (637 points, CM02; activities, then actors)"
  for engine in activities actors; do
    /usr/bin/time -f '%e' -o "$out/sweep-$engine.time" "$bin" sweep \
      "$root/scenarios/whatif-network.toml" --cache-dir "$cache/replay" --jobs 2 \
      --replay "$engine" --out "$out/sweep-$engine.jsonl" >"$out/sweep-$engine.txt" 2>&1 ||
      die "sweep ($engine) failed (see $out/sweep-$engine.txt)"
  done
fi

if wanted smpi; then
  step "SMPI baseline (a Table 2 frame under smpirun beside the S4U engine)"
  if [[ -x $root/build/sortlast-smpi ]] && command -v smpirun >/dev/null; then
    SORTLAST_CACHE_DIR=$cache/smpi OUT=$out/smpi "$root/tools/smpi-crosscheck.sh" \
      >"$out/smpi.txt" 2>&1 || die "tools/smpi-crosscheck.sh failed (see $out/smpi.txt)"
  else
    echo "not measured: no build/sortlast-smpi or no smpirun" >"$out/smpi.txt"
  fi
fi

if wanted profiles; then
  step "profiles (perf record: live Table 2 case, replayed 1024 frame, live 1024 frame)"
  command -v perf >/dev/null || die "perf missing (apt-get install linux-perf)"
  # kernel samples need perf_event_paranoid <= 1 (root may lower it; otherwise user space only)
  if [[ $(cat /proc/sys/kernel/perf_event_paranoid) -gt 1 ]]; then
    echo 1 >/proc/sys/kernel/perf_event_paranoid 2>/dev/null || true
  fi
  profile() { # NAME CMD...
    local name=$1; shift
    perf record -q -e cpu-clock -F 2000 -o "$out/$name.perf.data" -- "$@" >/dev/null 2>&1 ||
      die "profiling $name failed"
    {
      echo "# $name: $*"
      perf report -i "$out/$name.perf.data" --stdio --no-children --sort dso -g none \
        --percent-limit 1 2>/dev/null | grep -E '^ +[0-9]' || true
      echo "#"
      # (head closes the pipe early: not a failure)
      { perf report -i "$out/$name.perf.data" --stdio --no-children --sort dso,symbol -g none \
        --percent-limit 0.7 2>/dev/null | grep -E '^ +[0-9]' | cut -c1-160 | head -20; } || true
    } >"$out/$name.profile.txt"
    rm -f "$out/$name.perf.data"
  }
  # a live Table 2 case (its subimages cached first; no trace to replay)
  "$bin" render "$root/scenarios/table2.toml" --n 64 --view 0 --cache-dir "$cache/profile" \
    >/dev/null 2>&1
  rm -f "$cache/profile"/*.trace
  profile table2-live "$bin" case "$root/scenarios/table2.toml" --method BSLMBRC --n 64 --view 0 \
    --cache-dir "$cache/profile" --out "$out/profile-case.json"
  sc=$(frame_scenario)
  "$bin" render "$sc" --n 1024 --view 0 --cache-dir "$cache/frame" >/dev/null 2>&1 || true
  # the frame's trace exists after frame1024 (or after the live profile below)
  rm -f "$cache/frame"/*.trace
  profile frame1024-live "$bin" case "$sc" --method BSLMBRC --n 1024 --view 0 \
    --cache-dir "$cache/frame" --out "$out/profile-case.json"
  profile frame1024-replay "$bin" case "$sc" --method BSLMBRC --n 1024 --view 0 \
    --cache-dir "$cache/frame" --out "$out/profile-case.json"
  rm -f "$out/profile-case.json"
fi

echo "$((SECONDS - t_start))" >"$out/perf-seconds.txt"
step "done"
if ((page)); then
  /usr/bin/python3 "$root/tools/perf_report.py" "$out" "$root/docs/performance.md"
fi
