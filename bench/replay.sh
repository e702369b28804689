#!/usr/bin/env bash
# How fast a replayed case is, measured side by side in one run on a warm cache (issue 11):
#   - one Table 2 frame (7 methods x 12 views = 84 cases, n = 64) replayed with every case in a
#     process of its own (`sortlast run --per-process`: `sortlast case` per case, the path
#     before fork_pool) and with every case forked from one prepared process (the default);
#   - the engine alone: the case documents' wall_s (engine built, trace replayed);
#   - per point, the ladder's analytic and dag rungs against SimGrid CM02 (`sortlast accuracy`).
#
#   bench/replay.sh [--bin PATH] [--jobs J] [--cache-dir DIR]
# Prints one JSON object on stdout, a table on stderr.
set -euo pipefail
die() { echo "replay.sh: $*" >&2; exit 1; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$root/build/sortlast jobs=2 cache=/tmp/bench-cache
while (($#)); do
  [[ $# -ge 2 ]] || die "option $1 needs a value"
  case $1 in
    --bin) bin=$2 ;; --jobs) jobs=$2 ;; --cache-dir) cache=$2 ;;
    *) die "unknown option $1" ;;
  esac
  shift 2
done
[[ -x $bin ]] || die "no program $bin (build first)"
scenario=$root/scenarios/table2.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# warm the cache: subimages and work traces (the first run records them live)
"$bin" run "$scenario" --cache-dir "$cache" --jobs "$jobs" --out "$tmp/warm.json" >/dev/null 2>&1 ||
  die "warming run failed"
now() { date +%s.%N; }
t0=$(now); "$bin" run "$scenario" --cache-dir "$cache" --jobs "$jobs" --out "$tmp/pp.json" --per-process >/dev/null 2>&1
t1=$(now); "$bin" run "$scenario" --cache-dir "$cache" --jobs "$jobs" --out "$tmp/fork.json" >/dev/null 2>&1
t2=$(now)
"$bin" accuracy "$scenario" --cache-dir "$cache" --models analytic,dag,simgrid-CM02 \
  --out "$tmp/acc.json" >/dev/null 2>&1 || die "accuracy failed"
/usr/bin/python3 - "$tmp" "$t0" "$t1" "$t2" "$jobs" <<'PY'
import json, sys
tmp, t0, t1, t2, jobs = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
pp, fork = json.load(open(f"{tmp}/pp.json")), json.load(open(f"{tmp}/fork.json"))
def strip(x):
    if isinstance(x, dict): return {k: strip(v) for k, v in x.items() if k != "wall_s"}
    if isinstance(x, list): return [strip(v) for v in x]
    return x
cases = sum(c["views"] for c in fork["cases"])
engine = sum(c["wall_s"] for c in fork["cases"])  # summed over the cases' own processes
acc = json.load(open(f"{tmp}/acc.json"))
rung = {m["model"]: m["wall_s"] for m in acc["models"]}
out = {"cases": cases, "jobs": jobs,
       "per_process_ms_per_case": 1e3 * (t1 - t0) / cases, "forked_ms_per_case": 1e3 * (t2 - t1) / cases,
       "engine_ms_per_case": 1e3 * engine / cases, "identical": strip(pp["cases"]) == strip(fork["cases"]),
       "rung_wall_s": rung}
cm = rung.get("simgrid-CM02")
for r in ("analytic", "dag"):
    if cm and rung.get(r): out[f"{r}_speedup_vs_CM02"] = cm / rung[r]
print(json.dumps(out, indent=1))
print(f"{cases} replayed cases, --jobs {jobs}: per process {out['per_process_ms_per_case']:.1f} ms/case (wall), "
      f"forked {out['forked_ms_per_case']:.1f} ms/case (wall), engine alone {out['engine_ms_per_case']:.1f} ms/case "
      f"(CPU of one core); identical results: {out['identical']}", file=sys.stderr)
print("rungs, wall per frame: " + ", ".join(f"{k} {v:.3f} s" for k, v in rung.items()), file=sys.stderr)
PY
