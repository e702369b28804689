#!/usr/bin/env bash
# How the cost of one frame grows: wall time and peak RSS of one live case and of its replay,
# for n = 2, 4, ..., 1024 at 512^2 and for screens 256^2 .. 4096^2 at n = 64, for BSLMBRC,
# radix-k (k = 4 where it divides n, then one factor 2) and 2-3 swap (MBR + RLE).
#
#   bench/scaling.sh [--bin PATH] [--cache-dir DIR] [--out FILE] [--methods "A B"]
#                    [--n "2 4 ..."] [--screens "256 512 ..."]
#
# Each point: bench/live_case.sh (subimages rendered first, then the case run live with no
# trace to replay, under GNU time), then the same case again, which replays the trace the live
# run recorded (checked: trace_replayed = true), under GNU time. The work of the frame comes
# from that trace: pixels processed (scanned + composited + copied, every phase of every
# processor) and messages sent. One JSON object a point, a line each, in --out.
set -euo pipefail
die() { echo "scaling.sh: $*" >&2; exit 1; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$root/build/sortlast cache=/tmp/scaling-cache out=/dev/stdout
methods="BSLMBRC radixk 23swap-MBR-RLE"
ns="2 4 8 16 32 64 128 256 512 1024" screens="256 512 1024 2048 4096"
while (($#)); do
  [[ $# -ge 2 ]] || die "option $1 needs a value"
  case $1 in
    --bin) bin=$2 ;; --cache-dir) cache=$2 ;; --out) out=$2 ;; --methods) methods=$2 ;;
    --n) ns=$2 ;; --screens) screens=$2 ;;
    *) die "unknown option $1" ;;
  esac
  shift 2
done
[[ -x $bin ]] || die "no program $bin (build first)"
scenario=$root/bench/scaling.toml
tmp=$(mktemp -d)
replay_sc=$root/bench/.scaling-$$.toml # beside the original: relative platform names resolve
trap 'rm -rf "$tmp" "$replay_sc"' EXIT
mkdir -p "$cache"
: >"$tmp/points.jsonl"

# radix-k's factors for n = 2^s: fours, then a two if s is odd (Peterka et al.'s k = 4 choice).
radixk_name() {
  local n=$1 f=() m=$1
  while ((m % 4 == 0)); do f+=(4); m=$((m / 4)); done
  ((m == 2)) && f+=(2)
  local IFS=x
  echo "radixk${f[*]}-MBR-RLE"
}

# point METHOD N SIDE AXIS
point() {
  local method=$1 n=$2 side=$3 axis=$4
  [[ $method == radixk ]] && method=$(radixk_name "$n")
  local live
  live=$("$root/bench/live_case.sh" --bin "$bin" --scenario "$scenario" --method "$method" \
    --n "$n" --screen "${side}x${side}" --cache-dir "$cache" 2>"$tmp/live.err") ||
    die "live $method n=$n ${side}^2: $(tail -n 1 "$tmp/live.err")"
  local traces=("$cache"/*.trace)
  [[ ${#traces[@]} -eq 1 && -f ${traces[0]} ]] || die "expected one trace in $cache after the live run"
  # the replay: the same case on the same (temporary, screen-patched) scenario
  sed -E "/^\[scene\]/,/^\[/ s/^screen *=.*/screen = [$side, $side]/" "$scenario" >"$replay_sc"
  /usr/bin/time -f '%e %M' -o "$tmp/replay.time" "$bin" case "$replay_sc" --method "$method" \
    --n "$n" --view 0 --cache-dir "$cache" --out "$tmp/replay.json" >"$tmp/replay.log" 2>&1 ||
    die "replay $method n=$n ${side}^2: $(tail -n 1 "$tmp/replay.log")"
  "$bin" trace "${traces[0]}" --out "$tmp/trace.json" || die "cannot read ${traces[0]}"
  /usr/bin/python3 - "$axis" "$live" "$tmp/replay.time" "$tmp/replay.json" "$tmp/trace.json" \
    >>"$tmp/points.jsonl" <<'PY'
import json, sys
axis, live, time_file, replay_file, trace_file = sys.argv[1:]
live = json.loads(live)
wall, rss_kib = open(time_file).read().split()
replay = json.load(open(replay_file))
assert replay["trace_replayed"] is True, "the second run did not replay"
trace = json.load(open(trace_file))
pixels = messages = 0
for p in trace["processors"]:
    phases = [p["prepare"]] + [r[k] for r in p["rounds"] for k in ("pack", "absorb")]
    pixels += sum(c["scanned"] + c["composited"] + c["copied"] for c in phases)
    messages += sum(len(r["sends"]) for r in p["rounds"])
print(json.dumps({"axis": axis, "method": live["method"], "n": live["n"], "screen": live["screen"][0],
    "live_wall_s": live["wall_s"], "live_peak_rss_mib": live["peak_rss_mib"],
    "live_user_s": live["user_s"], "live_sys_s": live["sys_s"], "live_minor_faults": live["minor_faults"],
    "replay_wall_s": float(wall), "replay_peak_rss_mib": round(int(rss_kib) / 1024, 1),
    "pixels_processed": pixels, "messages": messages,
    "bytes_sent": replay["bytes_sent_total"], "nonblank_final": trace["nonblank_final"]}))
PY
  tail -n 1 "$tmp/points.jsonl" | /usr/bin/python3 -c '
import json, sys
p = json.load(sys.stdin)
print("%24s n=%-5d %4d^2  live %6.2f s %7.1f MiB   replay %6.2f s %6.1f MiB" % (p["method"], p["n"],
      p["screen"], p["live_wall_s"], p["live_peak_rss_mib"], p["replay_wall_s"],
      p["replay_peak_rss_mib"]), file=sys.stderr)' 
}

for method in $methods; do
  for n in $ns; do point "$method" "$n" 512 n; done
  for side in $screens; do [[ $side == 512 ]] || point "$method" 64 "$side" screen; done
done
cp "$tmp/points.jsonl" "$out"
