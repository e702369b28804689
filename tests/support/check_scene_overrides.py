#!/usr/bin/env python3
"""--volume and --transfer-function (issue 30): a scenario run on another volume or preset gives
what a scenario naming that volume or preset gives, to the byte.

For each override, `sortlast render BASE --volume X` (or --transfer-function P) must write the
same PNG as `sortlast render COPY`, where COPY is BASE's text edited to name X (or P), and a
different PNG from BASE itself (the override took effect). X is a phantom, and the real CT
series that python3-pydicom ships (that part is skipped, not passed, without the package).
`run --volume` must give the same results as `run COPY`, wall times aside.

Usage: check_scene_overrides.py SORTLAST SOURCE_DIR OUT_DIR
"""
import json
import os
import re
import subprocess
import sys

CT5N = "/usr/lib/python3/dist-packages/pydicom/data/test_files/dicomdirtests/98892001/CT5N"


def sortlast(binary, args):
    r = subprocess.run([binary] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAILED: sortlast {' '.join(args)} exited {r.returncode}\n{r.stderr}")
    return r


def png(binary, scenario, out, name, extra=()):
    path = os.path.join(out, name + ".png")
    sortlast(binary, ["render", scenario, "--png", path] + list(extra))
    with open(path, "rb") as f:
        return f.read()


def write(out, name, text):
    path = os.path.join(out, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def without_wall(doc):
    if isinstance(doc, dict):
        # views_replayed says whether the cache held the traces: the copy replays the override's
        return {k: without_wall(v) for k, v in doc.items()
                if "wall" not in k and k != "views_replayed"}
    if isinstance(doc, list):
        return [without_wall(v) for v in doc]
    return doc


def main():
    binary, source, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    base_path = os.path.join(source, "scenarios", "ci-check-table2.toml")
    with open(base_path) as f:
        base = f.read()
    # the copies keep the base's [run] and [[expect]]; platform names resolve from the source tree
    base = re.sub(r"\[\[expect\]\].*", "", base, flags=re.S)
    base = base.replace('platform = "myrinet2000"',
                        f'platform = "{os.path.join(source, "platforms", "myrinet2000.toml")}"')
    assert 'volume = "belly-v3"' in base and "size = [128, 128, 182]" in base
    base_file = write(out, "base.toml", base)

    # a phantom: the copy names it, without the base's size (the phantom's own applies)
    copy = write(out, "skull.toml", base.replace('volume = "belly-v3"', 'volume = "skull-v3"')
                 .replace("size = [128, 128, 182]\n", ""))
    over = png(binary, base_file, out, "over-skull", ["--volume", "skull-v3"])
    assert over == png(binary, copy, out, "copy-skull"), "--volume skull-v3 differs from the copy"
    assert over != png(binary, base_file, out, "base"), "--volume skull-v3 had no effect"

    # a preset
    copy = write(out, "bone.toml", base.replace('transfer_function = "ct-vessels-bone"',
                                               'transfer_function = "ct-bone"'))
    over = png(binary, base_file, out, "over-bone", ["--transfer-function", "ct-bone"])
    assert over == png(binary, copy, out, "copy-bone"), "--transfer-function differs from the copy"
    assert over != png(binary, base_file, out, "base2"), "--transfer-function had no effect"

    # run: the results of the override equal the copy's
    results = []
    for name, scenario, extra in (("run-over", base_file, ["--volume", "skull-v3"]),
                                  ("run-copy", os.path.join(out, "skull.toml"), [])):
        path = os.path.join(out, name + ".json")
        sortlast(binary, ["run", scenario, "--out", path] + extra)
        with open(path) as f:
            doc = json.load(f)
        results.append(without_wall(doc["cases"]))
    assert results[0] == results[1], "run --volume gives other cases than the copy"

    # a real DICOM series, by directory
    if not os.path.isdir(CT5N):
        print(f"SKIPPED (DICOM part): {CT5N} missing (python3-pydicom)")
        sys.exit(77)
    ct5n = os.path.join(source, "scenarios", "dicom-ct5n.toml")
    with open(ct5n) as f:
        text = f.read()
    copy = write(out, "ct5n.toml", text.replace('directory = "../data/ct5n-dicom"',
                                                f'directory = "{CT5N}"'))
    over = png(binary, ct5n, out, "over-ct5n", ["--volume", CT5N])
    assert over == png(binary, copy, out, "copy-ct5n"), "--volume DIR differs from the copy"
    print("--volume (phantom, DICOM directory) and --transfer-function equal their scenarios")


if __name__ == "__main__":
    main()
