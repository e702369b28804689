#!/usr/bin/env python3
"""Every run says what it simulated, and platforms compare like with like (issue 30).

Runs a small scenario on the scenario's own platform (Myrinet-2000, whose calibration has a
fitted network), under --platform myrinet2000 and --platform 10gbe, and a sweep with a
platform axis. The oracle is the files themselves, read with Python's tomllib: the platform
files' [network] and the calibration's [network_override]. Checks:
- the machine line (stdout, before the results) names platform, bandwidth, latency and their
  sources, the cost file and its compute host, model, protocol and noise;
- the results' "machine" carries the same values and sources;
- without --platform the fitted network is used; under --platform every platform takes its
  datasheet values, the fitted one included, with one warning line each on stderr;
- --network-values fitted under --platform myrinet2000 brings the fitted network back;
- a sweep over platforms records datasheet values for every point.

Usage: check_machine_lines.py SORTLAST SCENARIO PLATFORM_DIR OUT_DIR
"""
import json
import os
import subprocess
import sys
import tomllib


def run(sortlast, args):
    r = subprocess.run([sortlast] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAILED: sortlast {' '.join(args)} exited {r.returncode}\n{r.stderr}")
    return r


def machine_line(stdout):
    lines = [ln for ln in stdout.splitlines() if ln.startswith("machine: ")]
    assert len(lines) == 1, f"expected one machine line, got {lines}"
    return lines[0]


def warnings(stderr):
    return [ln for ln in stderr.splitlines() if ln.startswith("warning: ")]


def main():
    sortlast, scenario, platform_dir, out = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(platform_dir, "myrinet2000.toml"), "rb") as f:
        myrinet = tomllib.load(f)
    with open(os.path.join(platform_dir, "10gbe.toml"), "rb") as f:
        tengbe = tomllib.load(f)
    with open(os.path.join(platform_dir, myrinet["platform"]["calibration"]), "rb") as f:
        calibration = tomllib.load(f)
    fit = calibration["network_override"]
    assert fit["platform"] == "myrinet2000"
    assert fit["bandwidth_Bps"] != myrinet["network"]["bandwidth_Bps"], "the test needs a fit"

    def results(name, extra):
        path = os.path.join(out, name + ".json")
        r = run(sortlast, ["run", scenario, "--out", path] + extra)
        with open(path) as f:
            doc = json.load(f)
        line = machine_line(r.stdout)
        # the line comes before the results table
        assert r.stdout.index("machine: ") < r.stdout.index("method "), r.stdout
        return doc["machine"], line, warnings(r.stderr)

    # the scenario's own platform: the calibration's fitted network
    m, line, warn = results("own", [])
    assert m["bandwidth_Bps"] == fit["bandwidth_Bps"] and m["latency_s"] == fit["latency_s"], m
    assert m["bandwidth_source"].startswith("fitted, ") and m["network_values"] == "fitted", m
    assert m["datasheet_bandwidth_Bps"] == myrinet["network"]["bandwidth_Bps"], m
    assert warn == [], warn
    for part in ("machine: myrinet2000 ", "star, FATPIPE backbone",
                 f"bandwidth {fit['bandwidth_Bps'] / 1e6:.1f} MB/s (fitted, ",
                 f"datasheet {myrinet['network']['bandwidth_Bps'] / 1e6:.1f} MB/s",
                 f"latency {fit['latency_s'] * 1e6:.2f} us", "costs ",
                 calibration["calibration"]["compute_host"], "model CM02",
                 f"MPI protocol {myrinet['mpi']['overhead_s'] * 1e6:.2f} us per message",
                 "noise off"):
        assert part in line, f"{part!r} not in {line!r}"
    assert m["summary"] == line, (m["summary"], line)

    # --platform myrinet2000: a what-if, at the datasheet values, said in one warning
    m, line, warn = results("whatif-myrinet", ["--platform", "myrinet2000"])
    assert m["bandwidth_Bps"] == myrinet["network"]["bandwidth_Bps"], m
    assert m["latency_s"] == myrinet["network"]["latency_s"], m
    assert m["bandwidth_source"] == m["latency_source"], m
    assert m["bandwidth_source"].startswith("datasheet, ") and m["network_values"] == "datasheet"
    assert len(warn) == 1 and "fitted network for myrinet2000" in warn[0], warn
    assert "is not used" in warn[0] and "--network-values fitted" in warn[0], warn
    assert m["warnings"] == warn, (m["warnings"], warn)

    # --platform 10gbe: datasheet values and a warning that the costs carry over
    m, line, warn = results("whatif-10gbe", ["--platform", "10gbe"])
    assert m["bandwidth_Bps"] == tengbe["network"]["bandwidth_Bps"], m
    assert m["bandwidth_source"].startswith("datasheet, ") and "10gbe.toml" in line, m
    assert len(warn) == 1 and "was fitted on myrinet2000, applied to 10gbe" in warn[0], warn
    assert "compute costs" in warn[0] and "carry over" in warn[0], warn

    # an explicit choice wins over the rule
    m, line, warn = results("fitted-myrinet", ["--platform", "myrinet2000", "--network-values",
                                               "fitted"])
    assert m["bandwidth_Bps"] == fit["bandwidth_Bps"] and warn == [], (m, warn)
    m, line, warn = results("datasheet-own", ["--network-values", "datasheet"])
    assert m["bandwidth_Bps"] == myrinet["network"]["bandwidth_Bps"], m
    assert len(warn) == 1 and "so that platforms compare" not in warn[0], warn

    # a sweep over platforms: every point at its datasheet values
    sweep = os.path.join(out, "platforms.toml")
    with open(sweep, "w") as f:
        f.write(f'[sweep]\nscenario = "{os.path.abspath(scenario)}"\n'
                '[grid]\nplatform = ["myrinet2000", "10gbe"]\nmethod = ["BSLMBRC"]\n')
    jsonl = os.path.join(out, "platforms.jsonl")
    r = run(sortlast, ["sweep", sweep, "--out", jsonl, "--quiet"])
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("machine: ")]
    assert len(lines) == 2 and all("(datasheet, " in ln for ln in lines), lines
    with open(jsonl) as f:
        records = [json.loads(ln) for ln in f if '"point"' in ln]
    by_platform = {rec["machine"]["platform"]: rec["machine"] for rec in records}
    assert by_platform["myrinet2000"]["bandwidth_Bps"] == myrinet["network"]["bandwidth_Bps"]
    assert by_platform["10gbe"]["bandwidth_Bps"] == tengbe["network"]["bandwidth_Bps"]
    assert all(rec["machine"]["network_values"] == "datasheet" for rec in records), records
    # a shard prints its own points' machines: point 1 (10gbe) is shard 2 of 2
    r = run(sortlast, ["sweep", sweep, "--out", os.path.join(out, "shard.jsonl"), "--quiet",
                       "--shard", "2/2"])
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("machine: ")]
    assert len(lines) == 1 and lines[0].startswith("machine: 10gbe "), lines
    print("machine lines: fitted on the own platform, datasheet under --platform and in a "
          "platform sweep, one warning each")


if __name__ == "__main__":
    main()
