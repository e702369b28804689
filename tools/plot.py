#!/usr/bin/python3
"""Figures from sortlast's JSON results (matplotlib, PNG). Runs with Debian's python3 (python3-matplotlib).

  tools/plot.py accuracy ACCURACY.json --png error-vs-time.png   error of T_all against run time (log x)
  tools/plot.py fig9 RESULTS.json --png fig9.png                 per stage: max bytes sent, std across processors
  tools/plot.py fig11 ACCURACY.json --png fig11.png              bytes per processor: measured vs models
  tools/plot.py breakdown RESULTS.json --png breakdown.png       stacked T_cpy..T_fin per method
  tools/plot.py sparsity A.json[=label] B.json ... --png s.png   sparsity signatures (sortlast sparsity --json)
  tools/plot.py table2 RESULTS.json --png t2.png                 Table 2: our stacked breakdown beside the paper's
  tools/plot.py crossover SWEEP.jsonl --png c.png [--latency S]  fastest method per (bandwidth, latency); T_all vs bandwidth
  tools/plot.py fig8 SWEEP.jsonl --png fig8.png                  T_all against n per method, one panel per volume
"""
import argparse
import json
import os
import sys

try:  # the figures need matplotlib (python3-matplotlib); the markdown tables do not
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: E402
except ImportError:
    plt = None


def fail(msg):
    print(f"plot.py: error: {msg}", file=sys.stderr)
    sys.exit(1)


def load(path, key):
    try:
        with open(path) as f:
            doc = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if key not in doc:
        fail(f"{path}: no '{key}' (expected a sortlast {'accuracy' if key == 'models' else 'results'} file)")
    return doc


def save(fig, path):
    tmp = f"{path}.tmp.{os.getpid()}.png"
    fig.tight_layout()
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, path)  # never a half-written figure
    print(f"wrote {path}")


def accuracy(args):
    doc = load(args.input, "models")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for m in doc["models"]:
        if not m["cases"]:
            continue
        err = 100 * m["mean_abs_error"]
        ax.scatter(max(m["wall_s"], 1e-4), err, s=40)
        ax.annotate(m["model"], (max(m["wall_s"], 1e-4), err), textcoords="offset points", xytext=(5, 4), fontsize=8)
    ax.set_xscale("log")
    ax.set_xlabel("model run time, s (log)")
    ax.set_ylabel("mean |error| of T_all, %")
    ax.set_title(f"error vs run time: {os.path.basename(doc['scenario'])}")
    ax.grid(True, which="both", alpha=0.3)
    save(fig, args.png)


def fig9(args):
    doc = load(args.input, "cases")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for c in doc["cases"]:
        stages = range(1, len(c["stages"]) + 1)
        label = f"{c['method']} n={c['n']}"
        a1.plot(stages, [s["bytes_max"] / 1024 for s in c["stages"]], marker="o", label=label)
        a2.plot(stages, [s["bytes_std"] / 1024 for s in c["stages"]], marker="o", label=label)
    a1.set_title("maximum bytes sent by a processor")
    a2.set_title("standard deviation across processors")
    for a in (a1, a2):
        a.set_xlabel("stage")
        a.set_ylabel("KiB")
        a.grid(True, alpha=0.3)
    a1.legend(fontsize=7)
    save(fig, args.png)


def fig11(args):
    doc = load(args.input, "fig11")
    rows = doc["fig11"]
    n = [r["n"] for r in rows]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    ax.plot(n, [16 * r["nall_measured"] / 1024 for r in rows], "o-", label=f"measured ({rows[0]['method']})")
    ax.plot(n, [16 * r["nall_takeuchi_p0_model"] / 1024 for r in rows], "s--", label="Takeuchi, P0 = p n^-2/3")
    ax.plot(n, [16 * r["nall_takeuchi_p0_measured"] / 1024 for r in rows], "^--", label="Takeuchi, P0 measured")
    ax.plot(n, [16 * r["nall_ma"] / 1024 for r in rows], "v:", label="Ma et al.")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("processors n")
    ax.set_ylabel("KiB sent per processor (16 B x N_all)")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    save(fig, args.png)


def breakdown(args):
    doc = load(args.input, "cases")
    parts = ["cpy", "syn", "com", "cal", "fin"]
    cases = doc["cases"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    bottom = [0.0] * len(cases)
    for p in parts:
        vals = [c["breakdown_ms"][p] for c in cases]
        ax.bar([f"{c['method']}\nn={c['n']}" for c in cases], vals, bottom=bottom, label=f"T_{p}")
        bottom = [b + v for b, v in zip(bottom, vals)]
    ax.set_ylabel("ms")
    ax.legend(fontsize=8)
    save(fig, args.png)


def sparsity(args):
    """Signature per scene at one n: blank fractions inside BR / MBR spans, and the byte ratios."""
    scenes = []
    for spec in args.inputs:
        path, _, label = spec.partition("=")
        doc = load(path, "by_n")
        rows = [r for r in doc["by_n"] if r["n"] == args.n]
        if not rows:
            fail(f"{path}: no signature for n = {args.n}")
        real = doc["volume"] in ("nrrd", "metaimage", "raw")
        scenes.append((label or os.path.splitext(os.path.basename(doc["scenario"]))[0], real, rows[0]))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(13, 5.5))
    x = range(len(scenes))
    names = [f"{lab.replace(', ', chr(10))}\n({'real CT' if real else 'phantom'})" for lab, real, _ in scenes]
    w = 0.38
    a1.bar([i - w / 2 for i in x], [100 * r["blank_fraction_in_br"] for _, _, r in scenes], w, label="inside the BR")
    a1.bar([i + w / 2 for i in x], [100 * r["blank_fraction_in_mbr"] for _, _, r in scenes], w, label="inside the MBR spans")
    a1.set_ylabel("blank pixels, % of the rectangle(s)")
    a1.set_title(f"blank pixels inside the bounding rectangles, n = {args.n}")
    ratios = ["BSLMBR/BSLBR", "BSLBRC/BSLBR", "BSLMBRC/BSLMBR"]
    w3 = 0.26
    for k, name in enumerate(ratios):
        a2.bar([i + (k - 1) * w3 for i in x], [r.get("bytes_ratios", {}).get(name, float("nan")) for _, _, r in scenes], w3, label=name)
    a2.axhline(1.0, color="grey", lw=0.8)
    a2.set_ylabel("bytes sent, ratio")
    a2.set_title("what MBR and RLE save (bytes per processor)")
    for a in (a1, a2):
        a.set_xticks(list(x))
        a.set_xticklabels(names, fontsize=7, rotation=35, ha="right")
        a.grid(True, axis="y", alpha=0.3)
        a.legend(fontsize=7)
    save(fig, args.png)


def timeline(args):
    """The study's Fig. 4: per processor, its copy / wait / transfer / composite / finish
    intervals over time (from sortlast timeline --json)."""
    doc = load(args.input, "processors")
    colours = {"copy": "tab:blue", "wait": "tab:orange", "transfer": "tab:green",
               "composite": "tab:red", "finish": "lightgrey"}
    procs = doc["processors"]
    fig, ax = plt.subplots(figsize=(11, max(3.0, 0.18 * len(procs) + 1.5)))
    for p in procs:
        for phase, colour in colours.items():
            spans = [(i["begin_ms"], i["end_ms"] - i["begin_ms"]) for i in p["intervals"]
                     if i["phase"] == phase and i["end_ms"] > i["begin_ms"]]
            ax.broken_barh(spans, (p["rank"] - 0.4, 0.8), color=colour, linewidth=0)
    for phase, colour in colours.items():
        ax.bar(0, 0, color=colour, label=phase)  # legend entries
    ax.set_xlabel("simulated time (ms)")
    ax.set_ylabel("processor")
    ax.set_ylim(-0.6, len(procs) - 0.4)
    ax.invert_yaxis()
    ax.set_title(f"{doc['method']}, n = {doc['n']}, view {doc['view']}, {doc['platform']} "
                 f"({doc['model']}): T_all {doc['t_all_ms']:.1f} ms")
    ax.legend(ncol=5, fontsize=8, loc="lower right")
    save(fig, args.png)


def schedules_table(args):
    """Markdown: T_all (T_com) in ms per schedule, n and platform, from tools/schedules-table.sh."""
    import glob
    runs = {}
    for path in sorted(glob.glob(os.path.join(args.input, "n*-*.json"))):
        doc = load(path, "cases")
        for c in doc["cases"]:
            runs.setdefault((c["n"], c["platform"]), {})[c["method"]] = c["breakdown_ms"]
    if not runs:
        fail(f"{args.input}: no n*-*.json results")
    ns = sorted({n for n, _ in runs})
    platforms = sorted({p for _, p in runs}, key=lambda p: p != "myrinet2000")
    rows = [("BSLMBRC (binary swap, interleaved)", "BSLMBRC"), ("radix-k, best k-vector", None),
            ("2-3 swap", "23swap-MBR-RLE"), ("direct send", "directsend-MBR-RLE"),
            ("binary tree", "tree-MBR-RLE")]
    lines = ["T_all (T_com) in ms, mean over the 12 views; all schedules with MBR + RLE.", "",
             "The platform's MPI protocol is modelled (per-message CPU overhead o, eager below its",
             "threshold, rendezvous above: platforms/*.toml [mpi]); system noise is off. Schedules",
             "with many messages a round (direct send: n - 1, radix-k: k - 1) pay o per message but",
             "share one latency between their concurrent flows.", ""]
    head = "| schedule | " + " | ".join(f"{p} n = {n}" for p in platforms for n in ns) + " |"
    lines += [head, "|---" * (1 + len(ns) * len(platforms)) + "|"]
    for label, method in rows:
        cells = []
        for p in platforms:
            for n in ns:
                r = runs.get((n, p), {})
                if method is None:
                    radix = {m: b for m, b in r.items() if m.startswith("radixk")}
                    if not radix:
                        cells.append("-")
                        continue
                    best = min(radix, key=lambda m: radix[m]["all"])
                    cells.append(f"{radix[best]['all']:.1f} ({radix[best]['com']:.1f}) {best.split('-')[0][6:]}")
                else:
                    b = r.get(method)
                    cells.append(f"{b['all']:.1f} ({b['com']:.1f})" if b else "-")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines += ["", "Every radix-k k-vector (T_all, ms):", ""]
    for p in platforms:
        for n in ns:
            r = runs.get((n, p), {})
            radix = sorted((b["all"], m.split("-")[0][6:]) for m, b in r.items() if m.startswith("radixk"))
            lines.append(f"- {p}, n = {n}: " + ", ".join(f"{v} {t:.1f}" for t, v in radix))
    text = "\n".join(lines) + "\n"
    with open(args.output, "w") as f:
        f.write(text)
    print(text, end="")



PARTS = ["cpy", "syn", "com", "cal", "fin"]
PART_COLOURS = {"cpy": "#4c72b0", "syn": "#dd8452", "com": "#55a868", "cal": "#c44e52", "fin": "#8172b3"}
METHOD_STYLE = {"BS": "o-", "BSBRC": "s-", "BSLC": "^-", "BSLBR": "v--", "BSLBRC": "D--", "BSLMBR": "<:",
                "BSLMBRC": ">:"}


def table2(args):
    doc = load(args.input, "comparison")
    rows = doc["comparison"]["rows"]
    fig, ax = plt.subplots(figsize=(10, 4.8))
    width = 0.38
    for i, r in enumerate(rows):
        for off, key, hatch in ((-width / 2, "ours_ms", None), (width / 2, "paper_ms", "//")):
            bottom = 0.0
            for p in PARTS:
                v = r[key][p]
                ax.bar(i + off, v, width, bottom=bottom, color=PART_COLOURS[p], hatch=hatch, edgecolor="white",
                       linewidth=0.5, label=(f"T_{p}" if i == 0 and key == "ours_ms" else None))
                bottom += v
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels([f"{r['method']}{' *' if r['calibration'] else ''}" for r in rows])
    ax.set_ylabel("simulated time, ms (mean over processors and views)")
    ax.set_title("Table 2, n = 64: ours (left bar) beside the paper's (right bar, hatched); * calibration rows")
    ax.legend(fontsize=8, ncol=5)
    ax.grid(True, axis="y", alpha=0.3)
    save(fig, args.png)


def load_sweep(path):
    try:
        with open(path) as f:
            lines = [json.loads(line) for line in f if line.strip()]
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: {e}")
    if not lines or "sortlast_sweep" not in lines[0]:
        fail(f"{path}: not a sortlast sweep file (sortlast sweep writes one)")
    return lines[0], lines[1:]


def crossover(args):
    head, records = load_sweep(args.input)
    bw_key, lat_key = "network.bandwidth_Bps", "network.latency_s"
    for k in (bw_key, lat_key):
        if k not in head["keys"]:
            fail(f"{args.input}: the sweep does not vary {k}")
    t = {}  # (bandwidth, latency) -> {method: T_all}
    for r in records:
        key = (r["values"][bw_key], r["values"][lat_key])
        for c in r["cases"]:
            t.setdefault(key, {})[c["method"]] = c["breakdown_ms"]["all"]
    bws = sorted({k[0] for k in t})
    lats = sorted({k[1] for k in t})
    methods = sorted({m for v in t.values() for m in v}, key=lambda m: list(METHOD_STYLE).index(m)
                     if m in METHOD_STYLE else 99)
    fig, (a1, a3, a2) = plt.subplots(1, 3, figsize=(17, 4.8))
    # the fastest method at each point
    import matplotlib.colors as mcolors
    cmap = plt.get_cmap("tab10")
    grid = [[methods.index(min(t[(b, l)], key=t[(b, l)].get)) if (b, l) in t else -1 for b in bws] for l in lats]

    def edges(v):
        e = [v[0] / (v[1] / v[0]) ** 0.5] + [(v[i] * v[i + 1]) ** 0.5 for i in range(len(v) - 1)]
        return e + [v[-1] * (v[-1] / v[-2]) ** 0.5]
    a1.pcolormesh([b / 1e6 for b in edges(bws)], [l * 1e6 for l in edges(lats)], grid,
                  cmap=mcolors.ListedColormap([cmap(i) for i in range(len(methods))]),
                  vmin=-0.5, vmax=len(methods) - 0.5, shading="flat")
    a1.set_xscale("log")
    a1.set_yscale("log")
    a1.set_xlabel("link and backbone bandwidth, MB/s (log)")
    a1.set_ylabel("latency, us (log)")
    a1.set_title("fastest method (T_all)")
    used = sorted({g for row in grid for g in row if g >= 0})
    a1.legend(handles=[plt.Rectangle((0, 0), 1, 1, color=cmap(i)) for i in used], labels=[methods[i] for i in used],
              fontsize=8, loc="upper right")
    # what RLE buys on MBR: T_all(with RLE) / T_all(without) - 1, with the break-even line
    pair = ("BSLMBRC", "BSLMBR") if {"BSLMBRC", "BSLMBR"} <= set(methods) else None
    if pair:
        gain = [[100 * (t[(b, l)][pair[0]] / t[(b, l)][pair[1]] - 1) if (b, l) in t else float("nan") for b in bws]
                for l in lats]
        lim = max(abs(g) for row in gain for g in row)
        mesh = a3.pcolormesh([b / 1e6 for b in edges(bws)], [l * 1e6 for l in edges(lats)], gain, cmap="RdBu_r",
                             vmin=-lim, vmax=lim, shading="flat")
        fig.colorbar(mesh, ax=a3, label="%")
        if min(g for row in gain for g in row) < 0 < max(g for row in gain for g in row):
            a3.contour([b / 1e6 for b in bws], [l * 1e6 for l in lats], gain, levels=[0], colors="k")
        a3.set_title(f"T_all {pair[0]} / {pair[1]} - 1 (blue: RLE pays)")
    a3.set_xscale("log")
    a3.set_yscale("log")
    a3.set_xlabel("link and backbone bandwidth, MB/s (log)")
    a3.set_ylabel("latency, us (log)")
    # T_all against bandwidth at one latency, with the points where the winner changes
    lat = min(lats, key=lambda l: abs(l - args.latency)) if args.latency else lats[0]
    for m in methods:
        xs = [b for b in bws if (b, lat) in t and m in t[(b, lat)]]
        a2.plot([b / 1e6 for b in xs], [t[(b, lat)][m] for b in xs], METHOD_STYLE.get(m, "o-"), label=m, markersize=4)
    winners = [min(t[(b, lat)], key=t[(b, lat)].get) for b in bws if (b, lat) in t]
    for i in range(1, len(winners)):
        if winners[i] != winners[i - 1]:
            x = (bws[i - 1] * bws[i]) ** 0.5 / 1e6
            a2.axvline(x, color="grey", linestyle=":", linewidth=1)
            a2.annotate(f"{winners[i - 1]} -> {winners[i]}", (x, a2.get_ylim()[1] if False else max(
                t[(bws[i], lat)].values())), fontsize=7, rotation=90, va="top", ha="right")
    # where two methods' curves cross (x): e.g. interleaving without rectangles against BS
    for i, m1 in enumerate(methods):
        for m2 in methods[i + 1:]:
            xs = [b for b in bws if (b, lat) in t and m1 in t[(b, lat)] and m2 in t[(b, lat)]]
            d = [t[(b, lat)][m1] - t[(b, lat)][m2] for b in xs]
            for k in range(1, len(xs)):
                if d[k - 1] * d[k] < 0:
                    f = d[k - 1] / (d[k - 1] - d[k])  # linear in log bandwidth
                    x = xs[k - 1] * (xs[k] / xs[k - 1]) ** f
                    y = t[(xs[k - 1], lat)][m1] + f * (t[(xs[k], lat)][m1] - t[(xs[k - 1], lat)][m1])
                    a2.plot([x / 1e6], [y], "kx", markersize=7)
                    a2.annotate(f"{m1}={m2}\n{x / 1e6:.0f} MB/s", (x / 1e6, y), fontsize=6, xytext=(4, 4),
                                textcoords="offset points")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("link and backbone bandwidth, MB/s (log)")
    a2.set_ylabel("T_all, ms (log)")
    a2.set_title(f"T_all at latency {lat * 1e6:g} us (x: curves cross; dotted: the fastest changes)",
                 fontsize=10)
    a2.legend(fontsize=7, ncol=2)
    a2.grid(True, which="both", alpha=0.3)
    save(fig, args.png)


def fig8(args):
    head, records = load_sweep(args.input)
    if "scenario" not in head["keys"] and "n" not in head["keys"]:
        fail(f"{args.input}: the sweep varies neither its scenario (volume) nor n")
    series = {}  # volume -> method -> [(n, T_all)]
    for r in records:
        for c in r["cases"]:
            series.setdefault(c["volume"], {}).setdefault(c["method"], []).append((c["n"], c["breakdown_ms"]["all"]))
    vols = list(series)
    fig, axes = plt.subplots(1, len(vols), figsize=(4.2 * len(vols), 4.2), squeeze=False)
    for ax, v in zip(axes[0], vols):
        for m, pts in series[v].items():
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], METHOD_STYLE.get(m, "o-"), label=m, markersize=4)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("processors n")
        ax.set_ylabel("T_all, ms")
        ax.set_title(v)
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    save(fig, args.png)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="figure", required=True)
    for name, fn in [("accuracy", accuracy), ("fig9", fig9), ("fig11", fig11), ("breakdown", breakdown),
                     ("timeline", timeline), ("table2", table2), ("fig8", fig8)]:
        p = sub.add_parser(name)
        p.add_argument("input")
        p.add_argument("--png", required=True)
        p.set_defaults(fn=fn)
    p = sub.add_parser("sparsity")
    p.add_argument("inputs", nargs="+", help="sortlast sparsity --json files, each optionally =label")
    p.add_argument("--n", type=int, default=64)
    p.add_argument("--png", required=True)
    p.set_defaults(fn=sparsity)
    p = sub.add_parser("crossover")
    p.add_argument("input", help="sortlast sweep JSON Lines varying network.bandwidth_Bps and network.latency_s")
    p.add_argument("--latency", type=float, default=None, help="latency of the right panel, s (default: the lowest)")
    p.add_argument("--png", required=True)
    p.set_defaults(fn=crossover)
    p = sub.add_parser("schedules-table")
    p.add_argument("input", help="directory of tools/schedules-table.sh results")
    p.add_argument("output", help="markdown file to write")
    p.set_defaults(fn=schedules_table)
    args = ap.parse_args()
    if plt is None and args.figure != "schedules-table":
        fail("matplotlib is missing (tools/setup.sh installs python3-matplotlib)")
    args.fn(args)


if __name__ == "__main__":
    main()
