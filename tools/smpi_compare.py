#!/usr/bin/env python3
"""The S4U simulator's breakdown beside SMPI's for the same scenario (tools/smpi-crosscheck.sh):
per method the five parts and T_all of both (ms, mean over processors and views), the relative
difference of each part, and the wall time per simulated frame of each."""
import argparse
import json

PARTS = ["cpy", "syn", "com", "cal", "fin", "all"]


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("s4u")
    p.add_argument("smpi")
    p.add_argument("--s4u-wall", type=float, required=True, help="seconds of the S4U run")
    p.add_argument("--smpi-wall", type=float, required=True, help="seconds of the smpirun")
    p.add_argument("--check", action="store_true",
                   help="exit 1 unless both ran the same cases with the same bytes per round and "
                        "the same T_cpy and T_cal (the same cost model on the same counters)")
    a = p.parse_args()
    failures = []
    # cases by (method, n): a scenario may list several n (the SMPI run covers one)
    s4u = {(c["method"], c["n"]): c for c in json.load(open(a.s4u))["cases"]}
    smpi = {(c["method"], c["n"]): c for c in json.load(open(a.smpi))["cases"]}
    print(f"{'method':<14} {'engine':<6}" + "".join(f" {'T_' + x:>8}" for x in PARTS))
    frames_s4u = frames_smpi = 0
    for key, c in smpi.items():
        if key not in s4u:
            continue
        m = f"{key[0]} n={key[1]}"
        b, r = s4u[key]["breakdown_ms"], c["breakdown_ms"]
        frames_s4u += s4u[key]["views"]
        frames_smpi += c["views"]
        print(f"{m:<14} {'S4U':<6}" + "".join(f" {b[x]:8.2f}" for x in PARTS))
        print(f"{'':<14} {'SMPI':<6}" + "".join(f" {r[x]:8.2f}" for x in PARTS))
        print(f"{'':<14} {'diff':<6}" + "".join(
            f" {(100 * (r[x] / b[x] - 1)) if b[x] > 1e-9 else 0:+7.0f}%" for x in PARTS))
        if s4u[key]["stages"] != c["stages"]:
            failures.append(f"{m}: bytes per round differ")
        for x in ("cpy", "cal"):
            if abs(r[x] - b[x]) > 1e-9 * max(1.0, abs(b[x])):
                failures.append(f"{m}: T_{x} {r[x]} ms in SMPI, {b[x]} ms in S4U")
    print(f"wall per simulated frame: S4U {1e3 * a.s4u_wall / max(1, frames_s4u):.0f} ms "
          f"({frames_s4u} frames replayed from traces in {a.s4u_wall:.1f} s), "
          f"SMPI {1e3 * a.smpi_wall / max(1, frames_smpi):.0f} ms "
          f"({frames_smpi} frames, kernels run live, in {a.smpi_wall:.1f} s)")
    if not any(k in s4u for k in smpi):
        failures.append("no case in both runs")
    for f in failures:
        print("smpi_compare: " + f)
    if a.check and failures:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
