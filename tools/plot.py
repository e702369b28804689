#!/usr/bin/python3
"""Figures from sortlast's JSON results (matplotlib, PNG). Runs with Debian's python3 (python3-matplotlib).

  tools/plot.py accuracy ACCURACY.json --png error-vs-time.png   error of T_all against run time (log x)
  tools/plot.py fig9 RESULTS.json --png fig9.png                 per stage: max bytes sent, std across processors
  tools/plot.py fig11 ACCURACY.json --png fig11.png              bytes per processor: measured vs models
  tools/plot.py breakdown RESULTS.json --png breakdown.png       stacked T_cpy..T_fin per method
  tools/plot.py sparsity A.json[=label] B.json ... --png s.png   sparsity signatures (sortlast sparsity --json)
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="figure", required=True)
    for name, fn in [("accuracy", accuracy), ("fig9", fig9), ("fig11", fig11), ("breakdown", breakdown),
                     ("timeline", timeline)]:
        p = sub.add_parser(name)
        p.add_argument("input")
        p.add_argument("--png", required=True)
        p.set_defaults(fn=fn)
    p = sub.add_parser("sparsity")
    p.add_argument("inputs", nargs="+", help="sortlast sparsity --json files, each optionally =label")
    p.add_argument("--n", type=int, default=64)
    p.add_argument("--png", required=True)
    p.set_defaults(fn=sparsity)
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
