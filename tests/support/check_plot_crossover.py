#!/usr/bin/env python3
"""`sortlast plot crossover` and `summarize` on a one-axis sweep (issue 30): a bandwidth-only
sweep (one latency) draws a PNG, as a two-axis one does; a results file or a sweep without a
network axis is refused in one line, exit 1; summarize's CSV has a row per point and method.
Skipped (77) without matplotlib.

Usage: check_plot_crossover.py SORTLAST BASE_SCENARIO OUT_DIR
"""
import csv
import os
import subprocess
import sys


def run(args, expect=0):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode != expect:
        sys.exit(f"FAILED: {' '.join(args)} exited {r.returncode}, expected {expect}\n{r.stdout}{r.stderr}")
    return r


def main():
    sortlast, base, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    if subprocess.run(["/usr/bin/python3", "-c", "import matplotlib"]).returncode != 0:
        print("SKIPPED: no matplotlib")
        sys.exit(77)
    sweeps = {
        "bandwidth": '"network.bandwidth_Bps,network.backbone_bandwidth_Bps" = [1e7, 1e8, 1e9]\n',
        "two-axes": '"network.bandwidth_Bps,network.backbone_bandwidth_Bps" = [1e7, 1e9]\n'
                    '"network.latency_s" = [1e-6, 1e-4]\n',
        "no-network": 'views = [1, 2]\n',
    }
    for name, grid in sweeps.items():
        toml = os.path.join(out, name + ".toml")
        with open(toml, "w") as f:
            f.write(f'[sweep]\nscenario = "{os.path.abspath(base)}"\n[grid]\n{grid}'
                    'method = ["BS", "BSLMBRC"]\n')
        run([sortlast, "sweep", toml, "--out", os.path.join(out, name + ".jsonl"), "--quiet"])
    for name in ("bandwidth", "two-axes"):
        png = os.path.join(out, name + ".png")
        run([sortlast, "plot", "crossover", os.path.join(out, name + ".jsonl"), "--png", png])
        with open(png, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png}: not a PNG"
    # refusals: one line, exit 1, no figure
    for source in (os.path.join(out, "no-network.jsonl"), os.path.abspath(base)):
        png = os.path.join(out, "refused.png")
        r = run([sortlast, "plot", "crossover", source, "--png", png], expect=1)
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and lines[0].startswith("plot.py: error: "), r.stderr
        assert not os.path.exists(png), "a refused plot wrote a figure"
    # summarize: a row per (point, method) in the CSV, the tied keys as one column
    table = os.path.join(out, "bandwidth.csv")
    r = run([sortlast, "summarize", os.path.join(out, "bandwidth.jsonl"), "--csv", table])
    assert "6 of 6 points, 3 rows" in r.stdout, r.stdout
    with open(table) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 6, rows
    assert "network.bandwidth_Bps,network.backbone_bandwidth_Bps" in rows[0], rows[0].keys()
    for row in rows:
        parts = sum(float(row[k]) for k in ("T_cpy_ms", "T_syn_ms", "T_com_ms", "T_cal_ms", "T_fin_ms"))
        assert abs(parts - float(row["T_all_ms"])) <= 1e-9 * float(row["T_all_ms"]), row
    by_point = {}
    for row in rows:
        by_point.setdefault(row["network.bandwidth_Bps,network.backbone_bandwidth_Bps"], []).append(row)
    for point in by_point.values():
        fastest = min(point, key=lambda r: float(r["T_all_ms"]))
        assert fastest["rank"] == "1" and sorted(r["rank"] for r in point) == ["1", "2"], point
    print("crossover figures from a one-axis and a two-axis sweep; refusals in one line; summary CSV")


if __name__ == "__main__":
    main()
