#!/usr/bin/env bash
# How fast a replayed case is, actors, activities and dag side by side in one run, on a warm
# cache (issues 11 and 27):
#   - one Table 2 frame (7 methods x 12 views = 84 cases, n = 64) with every group of cases (one
#     method's 12 views on one engine, case_runner.hpp) forked from one prepared process (the
#     default), once per engine: `--replay actors` (one SimGrid actor per processor, the
#     reference) and `--replay activities` (no actor, the default); and, as the baseline, every
#     group in a process of its own (`--per-process`, the path before fork_pool);
#   - in the child: the case documents' wall_s (a group's wall time over its cases: engine
#     built, traces read, replayed), per engine;
#   - per frame in one engine (`sortlast accuracy`): the analytic and dag rungs against SimGrid
#     CM02 with each engine.
# Every timed step runs --reps times (default 3); the medians are reported, with every sample.
# The two engines' results must agree within 1e-9 of each case's T_all (checked here).
#
#   bench/replay.sh [--bin PATH] [--jobs J] [--cache-dir DIR] [--reps R]
# Prints one JSON object on stdout, a table on stderr.
set -euo pipefail
die() { echo "replay.sh: $*" >&2; exit 1; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$root/build/sortlast jobs=2 cache=/tmp/bench-cache reps=3
while (($#)); do
  [[ $# -ge 2 ]] || die "option $1 needs a value"
  case $1 in
    --bin) bin=$2 ;; --jobs) jobs=$2 ;; --cache-dir) cache=$2 ;; --reps) reps=$2 ;;
    *) die "unknown option $1" ;;
  esac
  shift 2
done
[[ -x $bin ]] || die "no program $bin (build first)"
[[ $reps =~ ^[1-9][0-9]*$ ]] || die "--reps $reps: expected a positive integer"
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "--jobs $jobs: expected a positive integer"
scenario=$root/scenarios/table2.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# warm the cache: subimages and work traces (the first run records them live)
"$bin" run "$scenario" --cache-dir "$cache" --jobs "$jobs" --out "$tmp/warm.json" >/dev/null 2>&1 ||
  die "warming run failed"
now() { date +%s.%N; }
# timed NAME ARGS...: one sample of `sortlast ARGS` into $tmp/NAME-<rep>.{json,wall}
timed() {
  local name=$1 rep=$2
  shift 2
  local t0 t1
  t0=$(now)
  "$bin" "$@" --cache-dir "$cache" --out "$tmp/$name-$rep.json" >"$tmp/$name-$rep.log" 2>&1 ||
    die "$name: $(tail -n 1 "$tmp/$name-$rep.log")"
  t1=$(now)
  echo "$t0 $t1" >"$tmp/$name-$rep.wall"
}
for ((r = 1; r <= reps; r++)); do
  timed per-process "$r" run "$scenario" --jobs "$jobs" --per-process
  timed fork-actors "$r" run "$scenario" --jobs "$jobs" --replay actors
  timed fork-activities "$r" run "$scenario" --jobs "$jobs" --replay activities
  timed acc-actors "$r" accuracy "$scenario" --models analytic,dag,simgrid-CM02 --replay actors
  timed acc-activities "$r" accuracy "$scenario" --models simgrid-CM02 --replay activities
done
/usr/bin/python3 - "$tmp" "$reps" "$jobs" <<'PY'
import json, statistics, sys
tmp, reps, jobs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def doc(name, r): return json.load(open(f"{tmp}/{name}-{r}.json"))
def wall(name, r):
    a, b = map(float, open(f"{tmp}/{name}-{r}.wall").read().split())
    return b - a
def strip(x):
    if isinstance(x, dict): return {k: strip(v) for k, v in x.items() if k != "wall_s"}
    if isinstance(x, list): return [strip(v) for v in x]
    return x
first = doc("fork-activities", 1)
cases = sum(c["views"] for c in first["cases"])
def summary(samples):
    return {"median": statistics.median(samples), "samples": samples}
out = {"cases": cases, "jobs": jobs, "reps": reps, "wall_ms_per_case": {}, "engine_ms_per_case": {}}
for name in ("per-process", "fork-actors", "fork-activities"):
    out["wall_ms_per_case"][name] = summary([1e3 * wall(name, r) / cases for r in range(1, reps + 1)])
for name in ("fork-actors", "fork-activities"):
    out["engine_ms_per_case"][name] = summary(
        [1e3 * sum(c["wall_s"] for c in doc(name, r)["cases"]) / cases for r in range(1, reps + 1)])
# per-process and forked give the same results; the two engines agree within 1e-9 of T_all
out["per_process_equals_forked"] = strip(doc("per-process", 1)["cases"]) == strip(first["cases"])
worst = 0.0
for a, b in zip(doc("fork-actors", 1)["cases"], first["cases"]):
    scale = a["breakdown_ms"]["all"]
    for part in a["breakdown_ms"]:
        worst = max(worst, abs(a["breakdown_ms"][part] - b["breakdown_ms"][part]) / scale)
    for va, vb in zip(a["breakdown_ms_per_view"], b["breakdown_ms_per_view"]):
        for part in va:
            worst = max(worst, abs(va[part] - vb[part]) / scale)
out["engines_max_difference_over_t_all"] = worst
rung = {}
for r in range(1, reps + 1):
    for m in doc("acc-actors", r)["models"]:
        key = m["model"] + (" (actors)" if m["model"].startswith("simgrid") else "")
        rung.setdefault(key, []).append(m["wall_s"])
    for m in doc("acc-activities", r)["models"]:
        rung.setdefault(m["model"] + " (activities)", []).append(m["wall_s"])
out["rung_wall_s_per_frame"] = {k: summary(v) for k, v in rung.items()}
print(json.dumps(out, indent=1))
w = out["wall_ms_per_case"]
print(f"{cases} replayed cases, --jobs {jobs}, median of {reps}: per process "
      f"{w['per-process']['median']:.1f} ms/case, forked actors {w['fork-actors']['median']:.1f}, "
      f"forked activities {w['fork-activities']['median']:.1f} (wall); in the child "
      f"{out['engine_ms_per_case']['fork-actors']['median']:.1f} / "
      f"{out['engine_ms_per_case']['fork-activities']['median']:.1f} ms/case; engines agree to "
      f"{worst:.1e} of T_all; per-process == forked: {out['per_process_equals_forked']}",
      file=sys.stderr)
print("rungs, wall per frame (median): " +
      ", ".join(f"{k} {v['median']:.3f} s" for k, v in out["rung_wall_s_per_frame"].items()),
      file=sys.stderr)
if worst > 1e-9 or not out["per_process_equals_forked"]:
    sys.exit("replay.sh: the engines disagree by more than 1e-9 of T_all, or per-process and forked differ")
PY
