#!/usr/bin/env python3
"""Compares the work traces of two cache directories case by case: the traces of schema 1
(positional counters, one partner per stage) against schema 2 (named fields, sends/receives per
round; schema 3 adds the byte codecs' counters, which schema 2 lacks, so they are not compared).
Cases are matched by their key without the version suffixes. Exit 1 on any difference.
Binary traces (schema 5, *.trace) are read through `sortlast trace` ($SORTLAST, else build/sortlast).
Usage: bench/compare_traces.py OLD_CACHE_DIR NEW_CACHE_DIR"""
import glob, json, os, re, subprocess, sys

SORTLAST = os.environ.get("SORTLAST", os.path.join(os.path.dirname(__file__), "..", "build", "sortlast"))

def documents(d):
    for f in sorted(glob.glob(d + "/*.trace.json")):
        yield json.load(open(f))
    for f in sorted(glob.glob(d + "/*.trace")):
        yield json.loads(subprocess.run([SORTLAST, "trace", f], check=True, capture_output=True,
                                        text=True).stdout)

NAMES = ["scanned", "copied", "runs_encoded", "composited", "runs_decoded", "rows_updated",
         "bytes_produced"]

def counters(c):
    return list(c) if isinstance(c, list) else [c[k] for k in NAMES]

def stages(p):
    out = []
    for s in p.get("stages", p.get("rounds")):
        if "sends" in s:
            assert len(s["sends"]) == 1 and len(s["receives"]) == 1, "binary swap: one peer"
            out.append((s["sends"][0]["to"], s["receives"][0]["in_front"],
                        s["sends"][0]["header_bytes"], s["sends"][0]["payload_bytes"],
                        s["receives"][0]["bytes"], s["sends"][0]["pixels"],
                        counters(s["pack"]), counters(s["absorb"])))
        else:
            out.append((s["partner"], s["partner_in_front"], s["header_bytes"], s["payload_bytes"],
                        s["bytes_received"], s["pixels_sent"], counters(s["pack"]),
                        counters(s["absorb"])))
    return out

def load(d):
    cases = {}
    for t in documents(d):
        key = re.sub(r" (trace|kernels)=\d+", "", t["key"])
        region = lambda r: r if isinstance(r, list) else [r[k] for k in ("x0", "x1", "y_first", "y_step", "rows")]
        cases[key] = (t["image_max_abs_error"], t["nonblank_final"], t["nonblank_p0_mean"],
                      [(counters(p["prepare"]), stages(p), region(p["final_region"]))
                       for p in t["processors"]])
    return cases

old, new = load(sys.argv[1]), load(sys.argv[2])
common = sorted(set(old) & set(new))
bad = [k for k in common if old[k] != new[k]]
print(f"{len(old)} old traces, {len(new)} new, {len(common)} matched, {len(bad)} differ")
sys.exit(1 if bad or not common or len(common) != len(old) else 0)
