#!/usr/bin/env bash
# Regenerates every figure and table that depends on the Table 2 scene or its calibration, from
# the committed scenarios and platforms/piii-1ghz.toml (after a build):
#   docs/figures/table2.png, docs/figures/breakdown-table2.png, docs/figures/fig9-table2.png,
#   docs/results.md's Table 2 block                                            (sortlast table2)
#   docs/figures/timeline-bs-n32.png, docs/figures/timeline-bslmbrc-n32.png                    (sortlast timeline)
#   docs/schedules-table.md                                                    (tools/schedules-table.sh)
#   docs/figures/crossover-network.png                       (sweep scenarios/whatif-network.toml)
#   docs/figures/fig8.png                                    (sweep scenarios/fig8.toml)
#   results/whatif-codecs-{myrinet,fastethernet}.json        (scenarios/whatif-codecs.toml)
#   docs/figures/accuracy-table2.png, docs/figures/fig11-belly.png            (sortlast accuracy, the model ladder)
# About 25-35 minutes on 2 cores from a cold cache (fig8 renders 3 volumes at six n); later
# runs replay. Usage: tools/figures.sh [step ...] with steps table2 timelines schedules codecs
# crossover fig8 accuracy (default: all, in that order).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${SORTLAST:-build/sortlast}
jobs=${JOBS:-2}
plot="/usr/bin/python3 tools/plot.py"
mkdir -p results docs/figures
steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(table2 timelines schedules codecs crossover fig8 accuracy)
for step in "${steps[@]}"; do
  echo "figures: $step" >&2
  case "$step" in
  table2)
    "$bin" table2 --jobs "$jobs" | tee results/table2.txt
    # docs/results.md's generated block: the table as the run printed it (wall time aside)
    /usr/bin/python3 - results/table2.txt docs/results.md <<'PY'
import re, sys
table = "".join(l for l in open(sys.argv[1]) if not l.startswith("wall "))
doc = open(sys.argv[2]).read()
block = "<!-- table2:begin -->\n```\n" + table + "```\n<!-- table2:end -->"
new = re.sub(r"<!-- table2:begin -->.*?<!-- table2:end -->", lambda m: block, doc, flags=re.S)
open(sys.argv[2] + ".tmp", "w").write(new)
PY
    mv docs/results.md.tmp docs/results.md
    $plot table2 results/table2.json --png docs/figures/table2.png
    $plot breakdown results/table2.json --png docs/figures/breakdown-table2.png
    $plot fig9 results/table2.json --png docs/figures/fig9-table2.png ;;
  timelines)
    for m in BS BSLMBRC; do
      lower=$(echo "$m" | tr '[:upper:]' '[:lower:]')
      "$bin" timeline scenarios/table2.toml --n 32 --method "$m" --view 0 \
        --json "results/timeline-$lower-n32.json" --png "docs/figures/timeline-$lower-n32.png"
    done ;;
  schedules) tools/schedules-table.sh ;;
  codecs)
    "$bin" run scenarios/whatif-codecs.toml --jobs "$jobs" --out results/whatif-codecs-myrinet.json
    "$bin" run scenarios/whatif-codecs.toml --platform fastethernet --jobs "$jobs" \
      --out results/whatif-codecs-fastethernet.json ;;
  crossover)
    rm -f results/whatif-network.jsonl
    "$bin" sweep scenarios/whatif-network.toml --jobs "$jobs" --out results/whatif-network.jsonl
    $plot crossover results/whatif-network.jsonl --png docs/figures/crossover-network.png ;;
  fig8)
    rm -f results/fig8.jsonl
    "$bin" sweep scenarios/fig8.toml --jobs "$jobs" --out results/fig8.jsonl
    $plot fig8 results/fig8.jsonl --png docs/figures/fig8.png ;;
  accuracy)
    "$bin" accuracy scenarios/table2.toml --fig11-n 2,4,8,16,32,64 --jobs "$jobs" \
      --out results/accuracy-table2.json
    $plot accuracy results/accuracy-table2.json --png docs/figures/accuracy-table2.png
    $plot fig11 results/accuracy-table2.json --png docs/figures/fig11-belly.png ;;
  *) echo "figures: unknown step '$step'" >&2; exit 2 ;;
  esac
done
