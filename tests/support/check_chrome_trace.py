#!/usr/bin/env python3
"""`sortlast timeline --chrome-trace` checked against the Trace Event Format's schema and rules.

check_chrome_trace.py PROGRAM SCHEMA WORKDIR: writes a small scenario into WORKDIR, runs
`PROGRAM timeline` on it with --json and --chrome-trace for a few methods, and checks the trace:
the schema (tests/support/trace_event_format.schema.json, python3-jsonschema), one named track
per processor, the complete events tiling each track from 0 to T_all exactly as the timeline's
intervals do, and one flow start and one flow end per message with the end not before the start.
Exit 0 on success, 1 on a failure (printed), 77 (skipped) without python3-jsonschema.
"""
import json
import os
import subprocess
import sys

try:
    import jsonschema
except ImportError:
    print("skipped: python3-jsonschema is not installed (tools/setup.sh installs it)")
    sys.exit(77)

program, schema_path, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
scenario = os.path.join(work, "c.toml")
with open(scenario, "w") as f:
    f.write('[scene]\nvolume = "blobs"\nsize = [40, 40, 40]\nscreen = [48, 48]\nviews = 1\n'
            '[run]\nn = [8]\n')
schema = json.load(open(schema_path))
failures = []
for method, n, messages in (("BSLMBRC", 8, 8 * 3), ("directsend-MBR-RLE", 8, 8 * 7),
                            ("23swap-BR-raw", 6, None)):
    tl, ct = os.path.join(work, method + ".json"), os.path.join(work, method + ".trace.json")
    subprocess.run([program, "timeline", scenario, "--n", str(n), "--method", method, "--json", tl,
                    "--chrome-trace", ct, "--cache-dir", os.path.join(work, "cache")],
                   check=True, stdout=subprocess.DEVNULL)
    trace, timeline = json.load(open(ct)), json.load(open(tl))
    try:
        jsonschema.validate(trace, schema)
    except jsonschema.ValidationError as e:
        failures.append(f"{method}: not the Trace Event Format: {e.message} at {list(e.path)}")
        continue
    events = trace["traceEvents"]
    names = {e["tid"]: e["args"]["name"] for e in events if e["ph"] == "M" and e["name"] == "thread_name"}
    if sorted(names) != list(range(n)):
        failures.append(f"{method}: tracks {sorted(names)}, expected processors 0..{n - 1}")
    t_all_us = timeline["t_all_ms"] * 1e3
    for p in timeline["processors"]:
        r = p["rank"]
        slices = sorted((e for e in events if e["ph"] == "X" and e["tid"] == r), key=lambda e: e["ts"])
        expected = [(i["phase"], i["begin_ms"] * 1e3, i["end_ms"] * 1e3) for i in p["intervals"]]
        got = [(e["name"], e["ts"], e["ts"] + e["dur"]) for e in slices]
        if len(got) != len(expected) or any(
                a[0] != b[0] or abs(a[1] - b[1]) > 1e-6 or abs(a[2] - b[2]) > 1e-6
                for a, b in zip(got, expected)):
            failures.append(f"{method}: processor {r}'s slices differ from its intervals")
        at = 0.0
        for name, begin, end in got:  # no gap, no overlap
            if abs(begin - at) > 1e-6:
                failures.append(f"{method}: processor {r}: {name} starts at {begin} us, not {at}")
                break
            at = end
        if abs(at - t_all_us) > 1e-6:
            failures.append(f"{method}: processor {r}'s track ends at {at} us, T_all is {t_all_us}")
    flows = {}
    for e in events:
        if e["ph"] in ("s", "f"):
            flows.setdefault(e["id"], []).append(e)
    if messages is not None and len(flows) != messages:
        failures.append(f"{method}: {len(flows)} flows, the schedule sends {messages} messages")
    for fid, pair in flows.items():
        phases = sorted(e["ph"] for e in pair)
        if phases != ["f", "s"]:
            failures.append(f"{method}: flow {fid} has events {phases}")
            continue
        s, f = (pair[0], pair[1]) if pair[0]["ph"] == "s" else (pair[1], pair[0])
        if f["ts"] < s["ts"] or s["tid"] == f["tid"]:
            failures.append(f"{method}: flow {fid} goes from {s['tid']} at {s['ts']} to {f['tid']} at {f['ts']}")
    # and the schema can fail: a complete event without its duration is refused
    broken = json.loads(json.dumps(trace))
    next(e for e in broken["traceEvents"] if e["ph"] == "X").pop("dur")
    try:
        jsonschema.validate(broken, schema)
        failures.append("the schema accepted a complete event without dur")
    except jsonschema.ValidationError:
        pass
for f in failures:
    print(f)
print(f"chrome trace: {'FAILED' if failures else 'passed'} ({len(failures)} failures)")
sys.exit(1 if failures else 0)
