#!/usr/bin/env bash
# Peak RSS, user/sys/wall time and minor page faults of ONE live (not replayed) simulated
# compositing case, without the cost of rendering its subimages.
#
#   bench/live_case.sh [--bin PATH] [--scenario FILE] [--method NAME] [--n N] [--view V]
#                      [--screen WxH] [--cache-dir DIR] [--min-free-mib M] [--timeout S]
#
# How: render the case's subimages once to fill the subimage cache, delete the work traces
# (*.trace) so that nothing can be replayed, then run the case under GNU `/usr/bin/time -v`:
# that run loads the cached subimages and runs the compositing kernels live. Prints one JSON object on stdout
# and a human line on stderr; exits nonzero with a one-line message on any failure.
set -euo pipefail

die() { echo "live_case.sh: $*" >&2; exit 1; }

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$root/build/sortlast scenario=$root/scenarios/table2.toml method=BSLMBRC n=64 view=0
screen='' cache=/tmp/bench-cache min_free_mib=2048 timeout_s=0
while (($#)); do
  [[ $# -ge 2 ]] || die "option $1 needs a value"
  case $1 in
    --bin) bin=$2 ;; --scenario) scenario=$2 ;; --method) method=$2 ;; --n) n=$2 ;;
    --view) view=$2 ;; --screen) screen=$2 ;; --cache-dir) cache=$2 ;;
    --min-free-mib) min_free_mib=$2 ;; --timeout) timeout_s=$2 ;;
    *) die "unknown option $1" ;;
  esac
  shift 2
done

# GNU time, not the shell keyword: only it reports peak RSS and page faults.
[[ -x /usr/bin/time ]] || die "/usr/bin/time missing (apt-get install time)"
command -v jq >/dev/null || die "jq missing (apt-get install jq)"
[[ -x $bin ]] || die "no executable $bin"
[[ -f $scenario ]] || die "no scenario $scenario"
scenario_name=$scenario  # as given, for the JSON (the copy below is temporary)
bin=$(realpath "$bin") scenario=$(realpath "$scenario")
mkdir -p "$cache"

tmp=$(mktemp -d /tmp/live_case.XXXXXX)
sc_copy=''
trap 'rm -rf "$tmp"; [[ -n $sc_copy ]] && rm -f "$sc_copy"; true' EXIT

# --screen: a copy of the scenario with only the [scene] table's `screen =` line changed. It
# sits beside the original because the scenario's relative paths (platforms, reference) are
# resolved against the scenario's own directory.
if [[ -n $screen ]]; then
  [[ $screen =~ ^([0-9]+)x([0-9]+)$ ]] || die "--screen wants WxH, got $screen"
  sc_copy=$(dirname "$scenario")/.bench-$$.toml
  sed -E "/^\[scene\]/,/^\[/ s/^screen *=.*/screen = [${BASH_REMATCH[1]}, ${BASH_REMATCH[2]}]/" \
    "$scenario" >"$sc_copy" || die "cannot write $sc_copy"
  scenario=$sc_copy
fi
screen_json=$(sed -nE '/^\[scene\]/,/^\[/ s/^screen *= *\[ *([0-9]+) *, *([0-9]+) *\].*/[\1,\2]/p' \
  "$scenario")
[[ -n $screen_json ]] || die "no 'screen = [W, H]' line in the [scene] table of $scenario"

# guarded LOG CMD...: runs CMD (output to LOG) in the background and, if MemAvailable drops
# under --min-free-mib or it runs longer than --timeout s (0: never), kills it (under time: its
# child, so that time still reports) and fails with $killed set: a big live case can otherwise
# exhaust this swapless machine.
killed=''
guarded() {
  local log=$1; shift
  "$@" >"$log" 2>&1 & local pid=$! t0=$SECONDS
  while kill -0 "$pid" 2>/dev/null; do
    local avail_mib=$(($(awk '/^MemAvailable:/ {print $2}' /proc/meminfo) / 1024))
    ((avail_mib < min_free_mib)) && killed="killed: free memory down to ${avail_mib} MiB"
    ((timeout_s > 0 && SECONDS - t0 > timeout_s)) && killed="killed: over ${timeout_s} s"
    if [[ -n $killed ]]; then
      pkill -KILL -P "$pid" 2>/dev/null || kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null
      return 1
    fi
    sleep 1
  done
  wait "$pid"
}
lastline() { tail -n 1 "$1" 2>/dev/null; }
field() { sed -nE "s/^\s*$1: *//p" "$tmp/time.txt" 2>/dev/null; }
subimages() { find "$cache" -maxdepth 1 -name '*.subimages' -printf '%f %s %T@\n' | sort; }

# (1) Fill the subimage cache. `render` goes through the same SceneRenderer cache as `case` but
# does not simulate: priming with `case` itself would be a whole live run (as big as the
# measured one) before the measured one.
guarded "$tmp/prime.log" "$bin" render "$scenario" --n "$n" --view "$view" --cache-dir "$cache" ||
  die "priming render ${killed:-failed}: $(lastline "$tmp/prime.log")"
# (2) No trace may be replayed: delete the work traces (from earlier runs), keep the subimages.
rm -f "$cache"/*.trace
# (3) The measured run.
before=$(subimages)
if ! guarded "$tmp/live.log" /usr/bin/time -v -o "$tmp/time.txt" "$bin" case "$scenario" \
  --method "$method" --n "$n" --view "$view" --cache-dir "$cache" --out "$tmp/live.json"; then
  peak=$(field 'Maximum resident set size \(kbytes\)')  # time still reports a killed child
  so_far=${peak:+ at peak RSS $((peak / 1024)) MiB, user $(field 'User time \(seconds\)') s,}
  so_far+=${peak:+ sys $(field 'System time \(seconds\)') s}
  die "measured run ${killed:-failed}$so_far: $(lastline "$tmp/live.log")"
fi
# It must have rendered nothing (no subimage file written) and replayed nothing.
[[ $(subimages) == "$before" ]] || die "measured run rendered (subimage cache changed)"
replayed=$(jq -r '.trace_replayed' "$tmp/live.json") || die "unreadable $tmp/live.json"
[[ $replayed == false ]] || die "measured run has trace_replayed=$replayed, not false"

rss_kib=$(field 'Maximum resident set size \(kbytes\)')
user=$(field 'User time \(seconds\)') sys=$(field 'System time \(seconds\)')
faults=$(field 'Minor \(reclaiming a frame\) page faults')
# Elapsed is h:mm:ss or m:ss.ss: fold it into seconds.
wall=$(field 'Elapsed \(wall clock\) time \(h:mm:ss or m:ss\)' |
  awk -F: '{s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; print s}')
[[ -n $rss_kib && -n $user && -n $sys && -n $faults && -n $wall ]] ||
  die "cannot parse $tmp/time.txt"

jq -cn --arg scenario "$scenario_name" --arg method "$method" \
  --argjson n "$n" --argjson view "$view" --argjson screen "$screen_json" \
  --argjson rss "$rss_kib" --argjson user "$user" --argjson sys "$sys" --argjson wall "$wall" \
  --argjson faults "$faults" '{scenario: $scenario, method: $method, n: $n, view: $view,
    screen: $screen, peak_rss_mib: (($rss / 1024 * 10 | round) / 10), user_s: $user,
    sys_s: $sys, wall_s: $wall, minor_faults: $faults,
    sys_over_user: (if $user > 0 then (($sys / $user * 1000 | round) / 1000) else null end),
    trace_replayed: false}'
echo "live_case: $method n=$n view=$view screen=$screen_json: peak $((rss_kib / 1024)) MiB," \
  "user ${user} s, sys ${sys} s, wall ${wall} s, ${faults} minor faults" >&2
