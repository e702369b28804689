#!/usr/bin/env python3
"""Predicted against measured breakdowns, part by part (tools/validate-mpi.sh writes the inputs).

Usage: validation_table.py OUT_DIR SCENARIO...   (prints Markdown)

For each scenario NAME: OUT_DIR/NAME-predicted.json (sortlast run) and NAME-measured-*.json
(sortlast-mpi runs; the median of each part over runs), OUT_DIR/NAME-host.toml (the host
costs used) and OUT_DIR/network.toml (the measured network).
"""
import glob
import json
import os
import statistics
import sys
import tomllib

PARTS = ["cpy", "syn", "com", "cal", "fin", "all"]


def cases(path):
    with open(path) as f:
        doc = json.load(f)
    return {c["method"]: c["breakdown_ms"] for c in doc["cases"]}, doc


def fmt_ms(v):
    return f"{v:.3f}" if v < 10 else f"{v:.2f}"


def main():
    out, scenarios = sys.argv[1], sys.argv[2:]
    with open(os.path.join(out, "network.toml"), "rb") as f:
        net = tomllib.load(f)
    print("# Predicted against measured, per method\n")
    print(f"Network (measured by ping-pong, `network.toml`): latency "
          f"{1e6 * net['network']['latency_s']:.2f} us, bandwidth "
          f"{1e-6 * net['network']['bandwidth_Bps']:.0f} MB/s, eager limit "
          f"{net['mpi']['eager_threshold_bytes']} B.")
    cold_file = os.path.join(out, "network-cold.toml")
    if os.path.exists(cold_file):
        with open(cold_file, "rb") as f:
            cold_net = tomllib.load(f)
        print(f"With cold buffers (`network-cold.toml`): latency "
              f"{1e6 * cold_net['network']['latency_s']:.2f} us, bandwidth "
              f"{1e-6 * cold_net['network']['bandwidth_Bps']:.0f} MB/s.")
    print()
    summary = []
    for scenario in scenarios:
        name = os.path.splitext(os.path.basename(scenario))[0]
        predicted, pdoc = cases(os.path.join(out, f"{name}-predicted.json"))
        runs = [cases(p)[0] for p in sorted(glob.glob(os.path.join(out, f"{name}-measured-*.json")))]
        with open(os.path.join(out, f"{name}-host.toml"), "rb") as f:
            host = tomllib.load(f)
        n = pdoc["cases"][0]["n"]
        print(f"## {name} (n = {n}, {len(runs)} measured runs, median per part)\n")
        print(f"Host costs: `{name}-host.toml` ({host['host'].get('cpu', '?')}, "
              f"{host['host'].get('date', '?')}); each cell is predicted / measured in ms.\n")
        print("| method | " + " | ".join(f"T_{p}" for p in PARTS) + " | T_all error |")
        print("|---|" + "---:|" * (len(PARTS) + 1))
        errors = []
        part_sums = {p: [0.0, 0.0] for p in PARTS}
        for method, pb in predicted.items():
            measured = {p: statistics.median(r[method][p] for r in runs if method in r)
                        for p in PARTS}
            err = pb["all"] / measured["all"] - 1 if measured["all"] > 0 else float("nan")
            errors.append(abs(err))
            for p in PARTS:
                part_sums[p][0] += pb[p]
                part_sums[p][1] += measured[p]
            cells = " | ".join(f"{fmt_ms(pb[p])} / {fmt_ms(measured[p])}" for p in PARTS)
            print(f"| {method} | {cells} | {100 * err:+.0f} % |")
        mean = statistics.mean(errors)
        spread = [statistics.pstdev([r[m]["all"] for r in runs]) / statistics.mean(
            [r[m]["all"] for r in runs]) for m in predicted if all(m in r for r in runs)]
        print(f"\nMean |T_all error| {100 * mean:.0f} % over {len(errors)} methods; run-to-run "
              f"spread of measured T_all (std / mean over runs): median "
              f"{100 * statistics.median(spread):.0f} %.")
        print("Sum over methods, predicted / measured ms: " + ", ".join(
            f"T_{p} {part_sums[p][0]:.2f} / {part_sums[p][1]:.2f}" for p in PARTS) + "\n")
        cold_path = os.path.join(out, f"{name}-predicted-cold.json")
        cold = None
        if os.path.exists(cold_path):
            cp = cases(cold_path)[0]
            errs = []
            for method, pb in cp.items():
                m_all = statistics.median(r[method]["all"] for r in runs if method in r)
                errs.append(abs(pb["all"] / m_all - 1))
            cold = (statistics.mean(errs), sum(pb["com"] for pb in cp.values()))
        summary.append((name, mean, part_sums["com"], cold))
    print("| scenario | mean abs T_all error | sum T_com predicted / measured ms | with the "
          "cold-buffer network: mean abs T_all error, sum T_com predicted |\n|---|---:|---:|---:|")
    for name, mean, com, cold in summary:
        tail = f"{100 * cold[0]:.0f} %, {cold[1]:.2f} ms" if cold else "-"
        print(f"| {name} | {100 * mean:.0f} % | {com[0]:.2f} / {com[1]:.2f} | {tail} |")


if __name__ == "__main__":
    main()
