#!/usr/bin/python3
"""Figures from sortlast's JSON results (matplotlib, PNG). Runs with Debian's python3 (python3-matplotlib).

  tools/plot.py accuracy ACCURACY.json --png error-vs-time.png   error of T_all against run time (log x)
  tools/plot.py fig9 RESULTS.json --png fig9.png                 per stage: max bytes sent, std across processors
  tools/plot.py fig11 ACCURACY.json --png fig11.png              bytes per processor: measured vs models
  tools/plot.py breakdown RESULTS.json --png breakdown.png       stacked T_cpy..T_fin per method
  tools/plot.py sparsity A.json[=label] B.json ... --png s.png   sparsity signatures (sortlast sparsity --json)
  tools/plot.py table2 RESULTS.json --png t2.png                 Table 2: our stacked breakdown beside the paper's
  tools/plot.py crossover SWEEP.jsonl --png c.png [--latency S | --at V] [--n N]
                                                                 one or two network axes: the fastest method per
                                                                 cell (two), T_all along the first with crossings
  tools/plot.py fig8 SWEEP.jsonl --png fig8.png                  T_all against n per method, one panel per volume
"""
import argparse
import json
import math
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
    try:
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, path)  # never a half-written figure
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        fail(f"{path}: cannot write the figure: {e.strerror or e}")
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
    """The header and the records of a sortlast sweep file (JSON Lines). A last line without its
    newline is a record cut short by a kill: dropped, as sortlast sweep --resume drops it."""
    try:
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
    except OSError as e:
        fail(f"{path}: {e.strerror or e}")
    except UnicodeDecodeError:
        fail(f"{path}: not a sortlast sweep file (not text; `sortlast sweep FILE.toml --out X.jsonl` writes one)")
    if not text.strip():
        fail(f"{path}: empty (expected a sortlast sweep file: `sortlast sweep FILE.toml --out X.jsonl`)")
    lines = text.split("\n")
    tail = lines.pop()  # "" when the file ends with its newline
    try:
        head = json.loads(lines[0] if lines else tail)
    except json.JSONDecodeError:
        head = None
    if not isinstance(head, dict) or "sortlast_sweep" not in head:
        what = "not a sortlast sweep file: its first line is not a sweep header"
        try:
            whole = json.loads(text)
        except json.JSONDecodeError:
            whole = None
        if isinstance(whole, dict):
            what = ("a sortlast results file (sortlast run), not a sweep" if "cases" in whole else
                    "a sortlast accuracy file, not a sweep" if "models" in whole else
                    "one JSON document, not a sortlast sweep file")
        fail(f"{path}: {what}; expected the JSON Lines that `sortlast sweep FILE.toml --out X.jsonl` writes")
    records = []
    for i, line in enumerate(lines[1:] + ([tail] if tail.strip() and lines else []), start=2):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
        except json.JSONDecodeError:
            if i == len(lines) + 1:  # the cut-short last line
                print(f"plot.py: note: {path}:{i}: a record cut short (dropped)", file=sys.stderr)
                continue
            fail(f"{path}:{i}: not a JSON record (the file is damaged)")
        if not isinstance(r, dict) or not isinstance(r.get("cases"), list) or not isinstance(r.get("values", {}), dict):
            fail(f"{path}:{i}: not a sweep record (expected an object with \"values\" and \"cases\")")
        records.append(r)
    if not records:
        fail(f"{path}: a sweep header but no records (the sweep has not finished a point)")
    return head, records


METHOD_ORDER = list(METHOD_STYLE)


def method_colours(methods):
    """One colour a method, the same in every panel: the seven binary-swap methods keep the
    colours of matplotlib's cycle in their usual order, the others take the next ones."""
    cmap = plt.get_cmap("tab10" if len(set(methods) | set(METHOD_ORDER)) <= 10 else "tab20")
    extra = [m for m in methods if m not in METHOD_ORDER]
    return {m: cmap((METHOD_ORDER + extra).index(m) % cmap.N) for m in methods}


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


AXIS_NAMES = {"network.bandwidth_Bps": "link bandwidth", "network.backbone_bandwidth_Bps": "backbone bandwidth",
              "network.latency_s": "latency", "network.loopback_bandwidth_Bps": "loopback bandwidth",
              "network.loopback_latency_s": "loopback latency"}


class Axis:
    """A network axis of a sweep: one key, or keys that always move together (tied, or zipped)."""

    def __init__(self, keys, values):
        self.keys = keys
        self.values = sorted(set(values))
        key = keys[0]
        self.unit, self.scale = ("MB/s", 1e-6) if key.endswith("_Bps") else ("us", 1e6) if key.endswith("_s") else ("", 1)
        self.log = self.values[0] > 0 and self.values[-1] / self.values[0] >= 10
        names = [AXIS_NAMES.get(k, k.split(".", 1)[1]) for k in keys]
        if names == ["link bandwidth", "backbone bandwidth"]:
            self.name = "link and backbone bandwidth"
        else:
            self.name = names[0] + (f" (with {', '.join(names[1:])})" if len(names) > 1 else "")

    def label(self):
        return f"{self.name}{', ' + self.unit if self.unit else ''}{' (log)' if self.log else ''}"

    def show(self, v):
        x = v * self.scale
        s = f"{x:.3g}"
        if "e" in s and 1e-3 <= abs(x) < 1e7:
            s = f"{x:.0f}" if abs(x) >= 1 else f"{x:.4f}".rstrip("0")
        return f"{s}{' ' + self.unit if self.unit else ''}"

    def edges(self):
        v = [x * self.scale for x in self.values]
        if len(v) == 1:
            return [v[0] / 2, v[0] * 2] if self.log else [v[0] - 0.5, v[0] + 0.5]
        if self.log:
            mid = [(v[i] * v[i + 1]) ** 0.5 for i in range(len(v) - 1)]
            return [v[0] ** 2 / mid[0]] + mid + [v[-1] ** 2 / mid[-1]]
        mid = [(v[i] + v[i + 1]) / 2 for i in range(len(v) - 1)]
        return [2 * v[0] - mid[0]] + mid + [2 * v[-1] - mid[-1]]

    def between(self, a, b, f):
        """The point a fraction f from a to b (along the axis' scale)."""
        return a * (b / a) ** f if self.log else a + f * (b - a)

    def nearest(self, want):
        key = (lambda v: abs(math.log(v / want))) if self.log and want > 0 else (lambda v: abs(v - want))
        return min(self.values, key=key)


def sweep_table(path, head, records, n_wanted):
    """{cell: {method: T_all, ms}} over the sweep's network axes (one or two), checking that the
    sweep is one crossover can draw; returns (axes, table, methods, fixed network values, n)."""
    if not isinstance(head.get("keys"), list):
        fail(f"{path}: the sweep header has no list of \"keys\" (expected a sortlast sweep file)")
    keys = [k for k in head["keys"] if isinstance(k, str)]
    net = [k for k in keys if k.startswith("network.")]
    used = [r for r in records if all(k in r.get("values", {}) for k in net)]
    if len(used) < len(records):
        print(f"plot.py: note: {path}: {len(records) - len(used)} records do not set every network key of the "
              f"sweep (explicit [[point]]s?): left out", file=sys.stderr)
    if not used:
        fail(f"{path}: no record sets the sweep's network keys ({', '.join(net) or 'none'})")
    distinct = {k: {json.dumps(r["values"].get(k), sort_keys=True) for r in used} for k in keys}
    varying = [k for k in keys if len(distinct[k]) > 1]
    others = [k for k in varying if not k.startswith("network.") and k != "method" and not (k == "n" and n_wanted)]
    if others:
        fail(f"{path}: the sweep also varies {', '.join(others)}; crossover expects one or two network.* axes "
             f"(and method) only{' (--n N picks one n)' if others == ['n'] else ''}")
    net_varying = [k for k in net if k in varying]
    for k in net_varying:
        bad = [r["values"][k] for r in used if not is_number(r["values"][k])]
        if bad:
            fail(f"{path}: {k} varies but is not numeric (e.g. {json.dumps(bad[0])}); crossover expects numeric network axes")
    groups = []  # keys that move together make one axis
    for k in net_varying:
        for g in groups:
            pairs = {(r["values"][g[0]], r["values"][k]) for r in used}
            if len(pairs) == len({p[0] for p in pairs}) == len({p[1] for p in pairs}):
                g.append(k)
                break
        else:
            groups.append([k])
    if not 1 <= len(groups) <= 2:
        what = (f"{len(groups)} numeric network axes ({', '.join('+'.join(g) for g in groups)})" if groups else
                f"no network.* key (it varies {', '.join(varying) or 'nothing'})")
        fail(f"{path}: the sweep varies {what}; crossover expects one or two, e.g. network.bandwidth_Bps "
             f"and network.latency_s")
    axes = [Axis(g, [r["values"][g[0]] for r in used]) for g in groups]
    fixed = {k: used[0]["values"][k] for k in net if k not in net_varying}
    ns = sorted({c.get("n") for r in used for c in r["cases"] if isinstance(c, dict) and isinstance(c.get("n"), int)})
    if n_wanted is not None:
        if n_wanted not in ns:
            fail(f"{path}: --n {n_wanted}: the sweep's cases have n = {', '.join(map(str, ns))}")
        n = n_wanted
    elif len(ns) > 1:
        fail(f"{path}: the sweep's points hold several n ({', '.join(map(str, ns))}); --n N picks one")
    else:
        n = ns[0] if ns else None
    table = {}
    for r in used:
        cell = tuple(r["values"][g[0]] for g in groups)
        for c in r["cases"]:
            if not isinstance(c, dict) or c.get("n") != n:
                continue
            m, t_all = c.get("method"), (c.get("breakdown_ms") or {}).get("all")
            if not isinstance(m, str) or not is_number(t_all):
                fail(f"{path}: point {r.get('point')}: a case without method and breakdown_ms.all (T_all, the mean over views)")
            if m in table.setdefault(cell, {}):
                fail(f"{path}: point {r.get('point')}: {m} appears twice at "
                     f"{', '.join(a.show(v) for a, v in zip(axes, cell))} (does the sweep vary something else?)")
            table[cell][m] = t_all
    methods = sorted({m for v in table.values() for m in v},
                     key=lambda m: (METHOD_ORDER.index(m) if m in METHOD_ORDER else len(METHOD_ORDER), m))
    if not methods:
        fail(f"{path}: no case with a T_all")
    return axes, table, methods, fixed, n


def fastest(times, methods):
    """The fastest method of a cell that has every method, else None."""
    if any(m not in times for m in methods):
        return None
    return min(methods, key=lambda m: times[m])


def place_labels(ax, points, fontsize=7):
    """Numbers beside points without overlap: each label, in the order given, takes the first
    offset around its point whose box (estimated in display units) meets no label placed before
    it; a label with no free place is left off (the caller's table lists every point)."""
    fig = ax.figure
    fig.canvas.draw()  # fixes the axes' limits and transforms
    scale = fig.dpi / 72.0
    placed = []
    offsets = [(4, 4), (4, -12), (-12, 4), (-12, -12), (4, 14), (4, -22), (-12, 14), (-12, -22),
               (14, -4), (-22, -4), (4, 24), (4, -32), (-12, 24), (-12, -32)]
    for (x, y), text in points:
        px, py = ax.transData.transform((x, y))
        w, h = (0.62 * fontsize * len(text) + 2) * scale, (fontsize + 2) * scale
        for dx, dy in offsets:
            box = (px + dx * scale, py + dy * scale, px + dx * scale + w, py + dy * scale + h)
            if all(box[2] < b[0] or box[0] > b[2] or box[3] < b[1] or box[1] > b[3] for b in placed):
                break
        else:
            continue
        placed.append(box)
        ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=fontsize,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8), zorder=6)


def crossings(axis, xs, curves, methods, ylog):
    """Along one axis: where two methods' T_all curves cross, between neighbouring points on the
    straight segments the plot draws (the axis' scale; T_all log if ylog), and the fastest
    method's segments. Returns ([(x, T, m1, m2, fastest_changes)], [(method, x_from, x_to)])."""
    out = []
    ty = math.log if ylog else (lambda v: v)
    un = math.exp if ylog else (lambda v: v)
    for i, m1 in enumerate(methods):
        for m2 in methods[i + 1:]:
            pts = [x for x in xs if m1 in curves[x] and m2 in curves[x]]
            d = [ty(curves[x][m1]) - ty(curves[x][m2]) for x in pts]
            for k in range(1, len(pts)):
                if d[k - 1] * d[k] < 0 or (d[k] == 0 and d[k - 1] != 0):
                    f = d[k - 1] / (d[k - 1] - d[k])
                    x = axis.between(pts[k - 1], pts[k], f)
                    y0, y1 = ty(curves[pts[k - 1]][m1]), ty(curves[pts[k]][m1])
                    out.append([x, un(y0 + f * (y1 - y0)), m1, m2, False])
    win = [(x, fastest(curves[x], methods)) for x in xs]
    win = [(x, w) for x, w in win if w]
    segments = []
    for k, (x, w) in enumerate(win):
        if segments and segments[-1][0] == w:
            segments[-1][2] = x
            continue
        if segments:  # the fastest changes between the previous point and this one
            x0, w0 = win[k - 1]
            for c in out:
                if {c[2], c[3]} == {w0, w} and x0 <= c[0] <= x:
                    c[4] = True
        segments.append([w, x, x])
    out.sort(key=lambda c: c[0])
    return out, segments


def crossover(args):
    """Which method is fastest where, over a sweep's network axes (one or two); T_all along the
    first axis with the points where the curves cross."""
    head, records = load_sweep(args.input)
    axes, t, methods, fixed, n = sweep_table(args.input, head, records, args.n)
    colour = method_colours(methods)
    ax0 = axes[0]
    # the T_all panel's slice: a value of the second axis (--at, or --latency when it is the latency)
    at = None
    if len(axes) == 2:
        ax1 = axes[1]
        want = args.at
        if args.latency is not None:
            if "network.latency_s" not in ax1.keys:
                where = "its first axis" if "network.latency_s" in ax0.keys else "no latency axis"
                fail(f"{args.input}: --latency: the sweep has {where}; --at V picks a value of its second axis "
                     f"({'+'.join(ax1.keys)})")
            want = args.latency
        at = ax1.nearest(want) if want is not None else ax1.values[len(ax1.values) // 2]
        if want is not None and not math.isclose(at, want, rel_tol=1e-6):
            print(f"plot.py: note: {'+'.join(ax1.keys)} = {want:g} is not a sweep value: the nearest, {at:g}",
                  file=sys.stderr)
        curves = {x: t.get((x, at), {}) for x in ax0.values}
    else:
        if args.latency is not None or args.at is not None:
            print("plot.py: note: --latency / --at ignored: the sweep has one network axis", file=sys.stderr)
        curves = {x: t.get((x,), {}) for x in ax0.values}
    ys = [v for c in curves.values() for v in c.values()]
    ylog = bool(ys) and min(ys) > 0 and max(ys) / min(ys) >= 3
    cross, segments = crossings(ax0, ax0.values, curves, methods, ylog)
    pair = ("BSLMBRC", "BSLMBR") if len(axes) == 2 and {"BSLMBRC", "BSLMBR"} <= set(methods) else None
    ratios = ([1.15] if len(axes) == 2 else []) + ([1.1] if pair else []) + [1.3, 0.6]
    fig, panels = plt.subplots(1, len(ratios), figsize=(4.4 * sum(ratios), 5.0), gridspec_kw={"width_ratios": ratios})
    panels = list(panels)
    text_ax = panels.pop()
    line_ax = panels.pop()
    context = [f"{AXIS_NAMES.get(k, k)} {Axis([k], [v]).show(v)}" for k, v in fixed.items() if is_number(v)]
    if len(axes) == 2:
        map_ax = panels.pop(0)
        winners = sorted({w for w in (fastest(v, methods) for v in t.values()) if w}, key=methods.index)
        grid, lead = [], []
        for y in ax1.values:
            row, lrow = [], []
            for x in ax0.values:
                times = t.get((x, y), {})
                w = fastest(times, methods)
                row.append(winners.index(w) if w else -1)
                rest = sorted(times[m] for m in methods if w and m != w)
                lrow.append(100 * (rest[0] / times[w] - 1) if w and rest and times[w] > 0 else float("nan"))
            grid.append(row)
            lead.append(lrow)
        import numpy as np
        import matplotlib.colors as mcolors
        cells = np.ma.masked_less(np.array(grid, dtype=float), 0)
        cmap = mcolors.ListedColormap([colour[w] for w in winners] or ["white"])
        cmap.set_bad("#dddddd")
        map_ax.pcolormesh(ax0.edges(), ax1.edges(), cells, cmap=cmap, vmin=-0.5, vmax=max(len(winners), 1) - 0.5,
                          shading="flat", edgecolors="white", linewidth=0.3)
        if len(ax0.values) * len(ax1.values) <= 260 and len(methods) > 1:
            for j, y in enumerate(ax1.values):
                for i, x in enumerate(ax0.values):
                    if grid[j][i] >= 0 and math.isfinite(lead[j][i]):
                        r, g, b, _ = colour[winners[grid[j][i]]]
                        ink = "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.55 else "white"
                        v = lead[j][i]
                        map_ax.text(x * ax0.scale, y * ax1.scale, f"{v:.0f}" if v >= 9.5 else f"{v:.1f}" if v >= 0.95 else f"{v:.2f}",
                                    ha="center", va="center", fontsize=6, color=ink)
        row = ax1.values.index(at)  # the T_all panel's row, outlined
        y_edges = ax1.edges()
        map_ax.add_patch(plt.Rectangle((ax0.edges()[0], y_edges[row]), ax0.edges()[-1] - ax0.edges()[0],
                                       y_edges[row + 1] - y_edges[row], fill=False, edgecolor="black",
                                       linewidth=1.5, zorder=4))
        for a, axis in ((map_ax.xaxis, ax0), (map_ax.yaxis, ax1)):
            if axis.log:
                (map_ax.set_xscale if a is map_ax.xaxis else map_ax.set_yscale)("log")
        map_ax.set_xlim(ax0.edges()[0], ax0.edges()[-1])
        map_ax.set_ylim(ax1.edges()[0], ax1.edges()[-1])
        map_ax.set_xlabel(ax0.label())
        map_ax.set_ylabel(ax1.label())
        only = f": {winners[0]} everywhere" if len(winners) == 1 else ""
        map_ax.set_title(f"fastest method (T_all){only}\nnumbers: % ahead of the runner-up; outlined: the T_all panel",
                         fontsize=9)
        map_ax.legend(handles=[plt.Rectangle((0, 0), 1, 1, color=colour[w]) for w in winners], labels=winners,
                      fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=min(len(winners), 4),
                      frameon=False, title="fastest somewhere (colour)", title_fontsize=7)
        if pair:
            gain_ax = panels.pop(0)
            gain = [[100 * (t[(x, y)][pair[0]] / t[(x, y)][pair[1]] - 1)
                     if all(m in t.get((x, y), {}) for m in pair) and t[(x, y)][pair[1]] > 0
                     else float("nan") for x in ax0.values] for y in ax1.values]
            finite = [g for row in gain for g in row if math.isfinite(g)]
            lim = max([abs(g) for g in finite] + [1e-9])
            mesh = gain_ax.pcolormesh(ax0.edges(), ax1.edges(), np.ma.masked_invalid(np.array(gain)), cmap="RdBu_r",
                                      vmin=-lim, vmax=lim, shading="flat")
            fig.colorbar(mesh, ax=gain_ax, label="%")
            if finite and min(finite) < 0 < max(finite) and len(ax0.values) > 1 and len(ax1.values) > 1:
                gain_ax.contour([x * ax0.scale for x in ax0.values], [y * ax1.scale for y in ax1.values],
                                np.ma.masked_invalid(np.array(gain)), levels=[0], colors="k")
            gain_ax.set_title(f"T_all {pair[0]} / {pair[1]} - 1 (blue: RLE pays)", fontsize=9)
            if ax0.log:
                gain_ax.set_xscale("log")
            if ax1.log:
                gain_ax.set_yscale("log")
            gain_ax.set_xlabel(ax0.label())
            gain_ax.set_ylabel(ax1.label())
        context.insert(0, f"{ax1.name} {ax1.show(at)}")
    # T_all along the first axis
    for m in methods:
        xs = [x for x in ax0.values if m in curves[x]]
        line_ax.plot([x * ax0.scale for x in xs], [curves[x][m] for x in xs], METHOD_STYLE.get(m, "o-"),
                     color=colour[m], label=m, markersize=4)
    if ax0.log:
        line_ax.set_xscale("log")
    if ylog:
        line_ax.set_yscale("log")
    labels = []
    for k, (x, y, m1, m2, change) in enumerate(cross, start=1):
        if change:
            line_ax.axvline(x * ax0.scale, color="grey", linestyle=":", linewidth=1)
            line_ax.plot([x * ax0.scale], [y], "o", color="black", markersize=5, zorder=5)
        else:
            line_ax.plot([x * ax0.scale], [y], "x", color="black", markersize=6, zorder=5)
        labels.append((not change, k, (x * ax0.scale, y), str(k)))
    line_ax.set_xlabel(ax0.label())
    line_ax.set_ylabel(f"T_all, ms{' (log)' if line_ax.get_yscale() == 'log' else ''}")
    line_ax.set_title(f"T_all{' at ' + ', '.join(context) if context else ''}{f', n = {n}' if n else ''}\n"
                      f"numbered: curves cross (dot and dotted line: the fastest changes)", fontsize=9)
    line_ax.legend(fontsize=7, ncol=2)
    line_ax.grid(True, which="both", alpha=0.3)
    place_labels(line_ax, [(xy, s) for _, _, xy, s in sorted(labels)])  # the fastest's changes first
    # the crossings as a table, so that no label has to carry them
    rows = ["fastest along the axis:"]
    for w, x0, x1 in segments:
        rows.append(f"  {w:<9} {ax0.show(x0)}" + (f" to {ax0.show(x1)}" if x1 != x0 else ""))
    if len(methods) < 2:
        rows.append("  (one method only)")
    rows += ["", "curves cross (interpolated):" if cross else "no curves cross"]
    shown = cross[:40 - len(rows)]
    for k, (x, y, m1, m2, change) in enumerate(shown, start=1):
        rows.append(f"{'*' if change else ' '}{k:>2} {m1 + '=' + m2:<16} {ax0.show(x)}, {y:.3g} ms")
    if len(cross) > len(shown):
        rows.append(f"  ... and {len(cross) - len(shown)} more")
    if any(c[4] for c in cross):
        rows += ["", "* the fastest method changes"]
    text_ax.axis("off")
    text_ax.text(0.0, 1.0, "\n".join(rows), family="monospace", fontsize=7, va="top", ha="left",
                 transform=text_ax.transAxes)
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
    p.add_argument("input", help="sortlast sweep JSON Lines varying one or two numeric network.* keys "
                   "(e.g. network.bandwidth_Bps, network.latency_s)")
    p.add_argument("--latency", type=float, default=None,
                   help="with two axes, the second the latency: the T_all panel's latency, s (default: the middle value)")
    p.add_argument("--at", type=float, default=None, metavar="V",
                   help="with two axes: the T_all panel's value of the second axis, in the sweep's units "
                   "(default: the middle value)")
    p.add_argument("--n", type=int, default=None, help="the n to draw when the sweep's points hold several")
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
