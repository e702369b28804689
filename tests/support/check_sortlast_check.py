#!/usr/bin/env python3
"""`sortlast check` end to end: a scenario with ten expectations of every kind holds on the
shipped machine; with noise on, two checks report the same to the byte; and a deliberate regression (the over operator three times as costly, a cost
constant edited in a copy of the calibration) fails exactly the expectations that depend on
compositing time, with exit 1, and a JUnit file whose structure a CI system reads.

Usage: check_sortlast_check.py SORTLAST SCENARIO CALIBRATION OUT_DIR
"""
import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

# The expectations a costlier over operator must break: those bounding T_cal or T_all from
# above, and the all-parts baseline; the image, the bytes, T_com, the rank and lower bounds do
# not depend on it (the names are the scenario's).
EXPECTED_TO_FAIL = {"T_all of BSLMBRC", "T_cal of every method", "no part slower than the baseline"}


def check(sortlast, scenario, out, name, extra):
    junit, report = os.path.join(out, name + ".xml"), os.path.join(out, name + ".json")
    run = subprocess.run([sortlast, "check", scenario, "--junit", junit, "--json", report] + extra,
                         capture_output=True, text=True)
    print(run.stdout, run.stderr, sep="")
    return run, junit, report


def junit_cases(path):
    root = ET.parse(path).getroot()  # python3's xml parser: the file must be well formed
    assert root.tag == "testsuites", root.tag
    suites = root.findall("testsuite")
    assert len(suites) == 1, "one testsuite"
    suite = suites[0]
    cases = suite.findall("testcase")
    assert int(suite.get("tests")) == len(cases), "tests attribute"
    failed = {c.get("name") for c in cases if c.find("failure") is not None}
    assert int(suite.get("failures")) == len(failed), "failures attribute"
    for c in cases:
        assert c.get("classname") and c.get("name") and c.get("time") is not None
    return {c.get("name") for c in cases}, failed


def main():
    sortlast, scenario, calibration, out = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    good, junit, report = check(sortlast, scenario, out, "good", [])
    if good.returncode != 0:
        print(f"check on the shipped machine exited {good.returncode}, expected 0")
        return 1
    names, failed = junit_cases(junit)
    if len(names) < 10 or failed:
        print(f"{len(names)} testcases, failed {failed}: expected ten or more, none failed")
        return 1
    with open(report) as f:
        doc = json.load(f)
    assert doc["passed"] is True and len(doc["expectations"]) == len(names)

    # deterministic with noise on: two checks of three seeded noise draws report the same
    reports = []
    for k in (1, 2):
        run, _, report = check(sortlast, scenario, out, f"noise-{k}", ["--noise", "on", "--seeds", "3"])
        if run.returncode not in (0, 1):
            print(f"check with noise exited {run.returncode}")
            return 1
        with open(report) as f:
            reports.append(f.read())
    if reports[0] != reports[1]:
        print("two checks with noise on gave different reports")
        return 1
    if reports[0] == open(os.path.join(out, "good.json")).read():
        print("noise on changed nothing: the determinism check would show nothing")
        return 1

    # the regression: over_per_pixel three times the calibration's
    with open(calibration) as f:
        text = f.read()
    m = re.search(r"^over_per_pixel = ([0-9.eE+-]+)", text, re.M)
    slower = text[:m.start(1)] + repr(3 * float(m.group(1))) + text[m.end(1):]
    costs = os.path.join(out, "slower-over.toml")
    with open(costs, "w") as f:
        f.write(slower)
    bad, junit, report = check(sortlast, scenario, out, "regressed", ["--costs", costs])
    if bad.returncode != 1:
        print(f"check of the regression exited {bad.returncode}, expected 1")
        return 1
    names, failed = junit_cases(junit)
    lines = {l.split(": ")[0][len("FAILED "):] for l in bad.stdout.splitlines()
             if l.startswith("FAILED ")}
    if failed != EXPECTED_TO_FAIL or lines != EXPECTED_TO_FAIL:
        print(f"failed {sorted(failed)} (lines {sorted(lines)}), expected {sorted(EXPECTED_TO_FAIL)}")
        return 1
    print(f"regression: exactly {sorted(failed)} failed, exit 1, JUnit well formed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
