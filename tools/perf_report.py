#!/usr/bin/python3
"""Rewrites the generated parts of docs/performance.md from a tools/perf.sh output folder.

  tools/perf_report.py DIR PAGE.md

The page's prose stays as written; each block between `<!-- perf:NAME -->` and
`<!-- /perf:NAME -->` is replaced by the table NAME made from DIR's files (machine, kernels,
vectorize, render, scaling, frame1024, replay, profiles, runtime). A block whose input is
missing says so instead of keeping stale numbers. The page is written to a temporary name and
renamed.
"""
import json
import os
import re
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def missing(what):
    return f"_not measured in this run ({what} missing)_"


def machine(d):
    m = load(f"{d}/machine.json")
    if not m:
        return missing("machine.json")
    rows = [("date (UTC)", m["date"]), ("commit", m["commit"]), ("CPU", m["cpu"]),
            ("cores", m["cores"]), ("memory", m["memory"]),
            ("caches (lscpu)", m["lscpu_caches"].replace(";", "; ")),
            ("L2 / L3 (sysconf)", f"{int(m['l2_bytes']) >> 10} KiB / {int(m['l3_bytes_sysconf']) >> 20} MiB"),
            ("L3 (sysfs, cpu0)", m["l3_sysfs"]), ("kernel", m["kernel"]), ("compiler", m["compiler"]),
            ("Release flags", f"`{m['release_flags']}`")]
    return "| | |\n|---|---|\n" + "\n".join(f"| {k} | {v} |" for k, v in rows)


def bench_rows(path):
    """name -> the run's row: the median of the repetitions where there are repetitions (its
    "spread" is their standard deviation over their mean), else the one iteration row."""
    j = load(path)
    if not j:
        return None, None
    rows, sd, mean = {}, {}, {}
    for b in j["benchmarks"]:
        if b.get("error_occurred"):
            continue
        name = b["run_name"].split("/min_time")[0].split("/repeats")[0]
        kind = b.get("run_type", "iteration")
        if kind == "iteration" and name not in rows:
            rows[name] = b
        elif kind == "aggregate":
            agg = b.get("aggregate_name")
            if agg == "median":
                rows[name] = b
            elif agg == "stddev":
                sd[name] = b
            elif agg == "mean":
                mean[name] = b
    for name, b in rows.items():
        if name in sd and name in mean and mean[name].get("bytes_per_second"):
            b["spread"] = sd[name].get("bytes_per_second", 0) / mean[name]["bytes_per_second"]
    return rows, j.get("context", {})


def kernels(d):
    rows, ctx = bench_rows(f"{d}/kernels.json")
    if not rows:
        return missing("kernels.json")
    out = []
    for level in ("L2", "L3", "DRAM"):
        p = f"mem/{level}/"
        if p + "triad" not in rows:
            continue
        bw = {k: rows[p + k]["bytes_per_second"] / 1e9 for k in ("copy", "triad", "read")}
        sp = lambda k: f" (spread {100 * rows[p + k]['spread']:.0f} %)" if "spread" in rows[p + k] else ""  # noqa: E731
        out.append(f"**{level}** working set: copy {bw['copy']:.1f} GB/s{sp('copy')}, triad "
                   f"{bw['triad']:.1f} GB/s{sp('triad')}, read {bw['read']:.1f} GB/s{sp('read')} "
                   f"(baselines of this run; medians of 3 repetitions)\n")
        out.append("| kernel | Mpixel/s | GB/s | spread | of triad | of read | target |")
        out.append("|---|---:|---:|---:|---:|---:|---|")
        for name, b in rows.items():
            if not name.startswith(p) or name[len(p):] in ("copy", "triad", "read"):
                continue
            k = name[len(p):]
            gbs = b["bytes_per_second"] / 1e9
            scan = k.startswith(("br/", "mbr/"))
            target = "-"
            if level == "DRAM" and scan and b.get("scanned_fraction", 1.0) < 0.5:
                # a dense image's scan stops at its first and last pixel of a row: two cache
                # lines a row, latency not bandwidth; the target is for scans that stream
                target = "n/a (examines 2 pixels a row)"
            elif level == "DRAM":
                ok = gbs / bw["read"] >= 0.8 if scan else gbs / bw["triad"] >= 0.6
                target = ("met" if ok else "**missed**") + (" (>= 80 % of read)" if scan else " (>= 60 % of triad)")
            note = ""
            if "scanned_fraction" in b:
                note = f" (scans {100 * b['scanned_fraction']:.1f} % of the pixels)"
            spread = f"{100 * b['spread']:.0f} %" if "spread" in b else "-"
            out.append(f"| {k}{note} | {b['items_per_second'] / 1e6:.0f} | {gbs:.2f} | {spread} | "
                       f"{100 * gbs / bw['triad']:.0f} % | {100 * gbs / bw['read']:.0f} % | {target} |")
        out.append("")
    sizes = []
    txt = f"{d}/kernels.txt"
    if os.path.exists(txt):
        sizes = [line.strip() for line in open(txt) if line.startswith("mem/") and ": " in line and "images" in line]
    if sizes:
        out.append("Working sets: " + "; ".join(f"`{s}`" for s in sizes))
    return "\n".join(out)


def vectorize(d):
    path = f"{d}/vectorize.txt"
    if not os.path.exists(path):
        return missing("vectorize.txt")
    lines = [l.rstrip() for l in open(path) if l.strip()]
    return "```\n" + "\n".join(lines) + "\n```" if lines else "_no loop lines reported_"


def render(d):
    rows, _ = bench_rows(f"{d}/render.json")
    if not rows:
        return missing("render.json")
    scenes = {}
    for name, b in rows.items():
        parts = name.split("/")
        if len(parts) >= 3 and parts[0] == "render":
            scenes.setdefault(parts[1], {})[parts[2]] = b
    out = ["Mean of the benchmark's 3 iterations (the console summary in `render.txt` takes the best).", "",
           "| scene | Msamples/s (all on) | samples (all on) | wall, all on (ms) | "
           "skipping: speed-up (wall off / on) | termination: speed-up (wall off / on) |",
           "|---|---:|---:|---:|---:|---:|"]
    for scene, v in scenes.items():
        a = v.get("all")
        if not a:
            continue
        ns, nt = v.get("no-skip"), v.get("no-termination")
        sp = lambda o: f"{o['real_time'] / a['real_time']:.2f} x ({o['samples'] / a['samples']:.2f} x samples)" if o else "-"  # noqa: E731
        out.append(f"| {scene} | {a['samples_per_s'] / 1e6:.1f} | {a['samples']:.3g} | {a['real_time']:.0f} | "
                   f"{sp(ns)} | {sp(nt)} |")
    return "\n".join(out)


def scaling(d):
    path = f"{d}/scaling.jsonl"
    if not os.path.exists(path):
        return missing("scaling.jsonl")
    pts = [json.loads(l) for l in open(path) if l.strip()]
    out = ["| method | n | screen | live wall (s) | live peak RSS (MiB) | replay wall (s) | "
           "replay peak RSS (MiB) | pixels processed | messages | bytes sent |",
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for p in pts:
        out.append(f"| {p['method']} | {p['n']} | {p['screen']}^2 | {p['live_wall_s']:.2f} | "
                   f"{p['live_peak_rss_mib']:.0f} | {p['replay_wall_s']:.2f} | {p['replay_peak_rss_mib']:.0f} | "
                   f"{p['pixels_processed']:.3g} | {p['messages']} | {p['bytes_sent']:.3g} |")
    fits = load(f"{d}/scaling-fits.json")
    if fits:
        out.append("")
        for axis, f in fits.items():
            lw, rw, rs = f["live_wall_s"], f["replay_wall_s"], f["live_peak_rss_mib"]
            out.append(f"- fits along {axis}: live wall = {lw['t0']:.3f} s + {lw['per_pixel'] * 1e9:.2f} ns x "
                       f"pixels; replay wall = {rw['t0']:.3f} s + {rw['per_message'] * 1e6:.1f} us x messages; "
                       f"live peak RSS = {rs['r0']:.0f} MiB + {rs['per_processor'] * 1024:.0f} KiB x n + "
                       f"{rs['per_pixel'] * 1048576:.1f} B x pixels")
    return "\n".join(out)


def actors_row(d):
    try:
        wall, rss = open(f"{d}/frame1024-replay-actors.time").read().split()
    except (OSError, ValueError):
        return "| replayed frame, actors | not measured | | | |"
    return f"| replayed frame, actors (`--replay actors`, the reference) | {float(wall):.2f} | {int(rss) / 1024:.0f} | | |"


def frame1024(d):
    live = None
    try:
        live = json.loads(open(f"{d}/frame1024-live.json").read())
    except (OSError, ValueError):
        pass
    rep = load(f"{d}/frame1024-replay.json")
    try:
        wall, rss = open(f"{d}/frame1024-replay.time").read().split()
    except (OSError, ValueError):
        wall = rss = None
    if not live or not rep or wall is None:
        return missing("frame1024-*")
    ok = lambda c: "met" if c else "**missed**"  # noqa: E731
    return "\n".join([
        "| 2048 x 2048, n = 1024, BSLMBRC | wall (s) | peak RSS (MiB) | target | |",
        "|---|---:|---:|---|---|",
        f"| live frame (subimages cached, no trace) | {live['wall_s']:.2f} | {live['peak_rss_mib']:.0f} | "
        f"<= 120 s, <= 4096 MiB | {ok(live['wall_s'] <= 120 and live['peak_rss_mib'] <= 4096)} |",
        f"| replayed frame, activities (trace_replayed = {str(rep['trace_replayed']).lower()}) | {float(wall):.2f} | "
        f"{int(rss) / 1024:.0f} | <= 0.5 s | {ok(float(wall) <= 0.5 and rep['trace_replayed'])} |",
        actors_row(d),
        "",
        f"Live: user {live['user_s']} s, sys {live['sys_s']} s, {live['minor_faults']} minor page faults."])


def replay(d):
    r = load(f"{d}/replay.json")
    if not r or "wall_ms_per_case" not in r:
        return missing("replay.json")
    w, e = r["wall_ms_per_case"], r["engine_ms_per_case"]
    base = w["per-process"]["median"]
    spread = lambda v: f"{min(v['samples']):.1f}-{max(v['samples']):.1f}"  # noqa: E731
    ok = lambda c: "met" if c else "**missed**"  # noqa: E731
    rows = [
        f"| Table 2, {r['cases']} replayed cases, --jobs {r['jobs']}, median of {r['reps']} | ms per case (wall) | range | ratio to one process per group | target |",
        "|---|---:|---:|---:|---|",
        f"| one process per group (`run --per-process`: a `sortlast case` process runs one method's 12 views, activities) | {base:.1f} | {spread(w['per-process'])} | 1 | |",
        f"| forked, actors (`--replay actors`, the reference) | {w['fork-actors']['median']:.1f} | {spread(w['fork-actors'])} | {w['fork-actors']['median'] / base:.2f} | |",
        f"| forked, activities (the default) | {w['fork-activities']['median']:.1f} | {spread(w['fork-activities'])} | {w['fork-activities']['median'] / base:.2f} | <= 10 ms: {ok(w['fork-activities']['median'] <= 10)} |",
        f"| in the child, actors (a group's wall time over its cases: engine built, traces read, replayed; one core) | {e['fork-actors']['median']:.1f} | {spread(e['fork-actors'])} | | |",
        f"| in the child, activities | {e['fork-activities']['median']:.1f} | {spread(e['fork-activities'])} | | |",
        "",
        f"The two engines agree to {r['engines_max_difference_over_t_all']:.1e} of T_all (every part, every view); "
        f"one process per group and forked give identical results: {r['per_process_equals_forked']}.",
        "",
        "| a whole frame (84 cases) per rung of `sortlast accuracy` (SimGrid rungs: a forked case per process, --jobs 2) | wall (s), median | range |",
        "|---|---:|---:|"]
    for k, v in r["rung_wall_s_per_frame"].items():
        rows.append(f"| {k} | {v['median']:.3f} | {min(v['samples']):.3f}-{max(v['samples']):.3f} |")
    return "\n".join(rows)


def sweep(d):
    rows = ["| `scenarios/whatif-network.toml`, 637 points x 12 views, CM02, --jobs 2 | wall (s) | target |",
            "|---|---:|---|"]
    for engine in ("activities", "actors"):
        try:
            wall = float(open(f"{d}/sweep-{engine}.time").read().split()[0])
        except (OSError, ValueError, IndexError):
            return missing(f"sweep-{engine}.time")
        target = "<= 60 s: " + ("met" if wall <= 60 else "**missed**") if engine == "activities" else ""
        rows.append(f"| {engine} | {wall:.1f} | {target} |")
    return "\n".join(rows)


def smpi(d):
    path = f"{d}/smpi.txt"
    if not os.path.exists(path):
        return missing("smpi.txt")
    lines = [l.rstrip() for l in open(path) if l.strip() and not l.startswith("==")]
    return "```\n" + "\n".join(lines) + "\n```"


def profiles(d):
    out = []
    for name in ("table2-live", "frame1024-replay", "frame1024-live"):
        path = f"{d}/{name}.profile.txt"
        if os.path.exists(path):
            out.append("```\n" + open(path).read().rstrip() + "\n```")
        else:
            out.append(missing(f"{name}.profile.txt"))
    return "\n\n".join(out)


def runtime(d):
    try:
        s = int(open(f"{d}/perf-seconds.txt").read())
    except (OSError, ValueError):
        return missing("perf-seconds.txt")
    return f"`tools/perf.sh` ran for {s // 60} min {s % 60} s."


BLOCKS = {"machine": machine, "kernels": kernels, "vectorize": vectorize, "render": render,
          "scaling": scaling, "frame1024": frame1024, "replay": replay, "sweep": sweep, "smpi": smpi, "profiles": profiles,
          "runtime": runtime}


# the tools/perf.sh step that makes each block's files
STEP_OF = {"runtime": "machine"}


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: perf_report.py DIR PAGE.md")
    d, page = argv[1], argv[2]
    text = open(page).read()
    run = set(open(f"{d}/steps-run.txt").read().split()) if os.path.exists(f"{d}/steps-run.txt") else None
    for name, make in BLOCKS.items():
        # the block's old body, if any, between the markers (which may be on adjacent lines)
        pattern = re.compile(rf"(<!-- perf:{name} -->\n)(?:.*?\n)?(<!-- /perf:{name} -->)", re.S)
        if not pattern.search(text):
            sys.exit(f"perf_report.py: {page}: no '<!-- perf:{name} -->' ... '<!-- /perf:{name} -->' block")
        step = STEP_OF.get(name, name)
        body = make(d)
        if run is not None and step not in run:
            note = f"_(from an earlier run: `--skip {step}` left this step out)_\n\n"
            if body.startswith("_not measured"):  # no files of it here: the page's block stays
                old = pattern.search(text).group(0).split("\n", 1)[1].rsplit("\n", 1)[0]
                if old.startswith("<!--"):  # the block was empty
                    old = body
                body = old if old.startswith("_(from an earlier run") else note + old
            else:
                body = note + body
        text = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
    tmp = page + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, page)


if __name__ == "__main__":
    main(sys.argv)
