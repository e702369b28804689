#!/usr/bin/env bash
# build/sortlast-mpi beside IceT's SimpleTiming on the same compositing job (issue 27): float
# RGBA images of --sizes pixels square, dense and sparse, on --np ranks of this machine, binary
# swap and radix-k, in ONE run, the two programs alternating job by job. Writes one JSON file
# (--out) and prints a markdown table on stdout; docs/performance-icet.md reads it.
#
#   bench/icet.sh --icet-src DIR | --icet-tests PATH [--icet-build DIR] [--sortlast-mpi PATH]
#                 [--baseline PATH] [--sizes "512 2048"] [--np "2 4"] [--frames 20]
#                 [--repeats 5] [--work DIR] [--out FILE] [--icet-label TEXT]
#
# IceT is not a dependency of this project and nothing here fetches it: this machine has no
# internet, so the user supplies IceT. Either --icet-src DIR, a checkout of IceT's source
# (https://gitlab.kitware.com/icet/icet, e.g. release 2.2), which this script configures and
# builds into --icet-build (default /tmp/icet-build: Release, its MPI layer and tests, no
# OpenGL, which SimpleTiming does not need), or --icet-tests PATH, an `icetTests_mpi` built
# already. --icet-label is free text recorded beside it (e.g. the IceT version and commit).
#
# The jobs, per size S and rank count np:
#   dense, IceT:  SimpleTiming -transparent -dense-images -bswap|-radixk -no-collect
#                 (every pixel of every rank is active; -transparent: 4 floats per pixel)
#   dense, ours:  belly-v3 through ct-soft-tissue, elevation 30, pixel_size 0.6 * 512 / S
#                 (the issue's dense 512^2 scene), azimuth 0 and 180 (both views look along the
#                 first k-d split, so at np = 2 each rank's subimage covers the screen), methods
#                 bswap-block-none-raw and radixk<np>-none-raw (every pixel sent, as IceT's
#                 dense images)
#   sparse, IceT: SimpleTiming -transparent -bswap|-radixk -no-collect (its sparse images,
#                 active-pixel run lengths inside each rank's projected bounds)
#   sparse, ours: belly-v3 fitted to the screen (pixel_size 0), same views, methods
#                 bswap-block-BR-RLE and radixk<np>-BR-RLE (bounding rectangle + run lengths)
# IceT is also run once more per job with its default image collection (the final image
# gathered to rank 0, as in the issue's data point); sortlast-mpi's T_all has no such gather.
# IceT's frame time: barrier, icetCompositeImage, barrier, the maximum over ranks, per frame
# (--frames frames, random rotations of its box, in one process). Ours: T_all of each view (the
# same on every rank), each method --repeats times in one sortlast-mpi process (2 views each),
# so that, as in IceT's run, only the first frames of a process find its memory cold. Medians
# with quartiles and extremes; ratio = ours / IceT. --baseline: another sortlast-mpi (e.g. an
# older build) measured the same way beside them. np above nproc is oversubscribed and marked so.
set -euo pipefail

die() { echo "icet.sh: $*" >&2; exit 1; }

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
command_line="bench/icet.sh $*"
icet='' icet_src='' icet_build=/tmp/icet-build ours=$root/build/sortlast-mpi baseline='' sizes='512 2048' nps='2 4' frames=20 repeats=5
work=/tmp/icet-bench out='' label=''
while (($#)); do
  [[ $# -ge 2 ]] || die "option $1 needs a value"
  case $1 in
    --icet-tests) icet=$2 ;; --icet-src) icet_src=$2 ;; --icet-build) icet_build=$2 ;;
    --sortlast-mpi) ours=$2 ;; --baseline) baseline=$2 ;;
    --sizes) sizes=$2 ;; --np) nps=$2 ;;
    --frames) frames=$2 ;; --repeats) repeats=$2 ;; --work) work=$2 ;; --out) out=$2 ;;
    --icet-label) label=$2 ;;
    *) die "unknown option $1 (see the header of bench/icet.sh)" ;;
  esac
  shift 2
done
if [[ -n $icet_src ]]; then
  [[ -z $icet ]] || die "--icet-src and --icet-tests: give one of them"
  [[ -f $icet_src/CMakeLists.txt && -d $icet_src/tests ]] ||
    die "--icet-src: $icet_src is not an IceT source tree (no CMakeLists.txt and tests/)"
  command -v cmake >/dev/null || die "cmake missing"
  icet_build=${icet_build%/}
  mkdir -p "$icet_build" || die "--icet-build: cannot create $icet_build"
  echo "icet.sh: building IceT from $icet_src into $icet_build" >&2
  cmake -S "$icet_src" -B "$icet_build" -DCMAKE_BUILD_TYPE=Release -DICET_USE_MPI=ON \
    -DICET_USE_OPENGL=OFF -DICET_BUILD_TESTING=ON >"$icet_build.log" 2>&1 ||
    die "configuring IceT failed (see $icet_build.log)"
  cmake --build "$icet_build" -j"$(nproc)" >>"$icet_build.log" 2>&1 ||
    die "building IceT failed (see $icet_build.log)"
  icet=$icet_build/bin/icetTests_mpi
  [[ -z $label ]] && label="IceT built from $icet_src"
fi
[[ -n $icet ]] || die "--icet-src DIR (IceT's source) or --icet-tests PATH (its icetTests_mpi) is required"
[[ -f $icet && -x $icet ]] || die "--icet-tests: $icet is not an executable file"
[[ -f $ours && -x $ours ]] || die "--sortlast-mpi: $ours is not an executable file (build the sortlast-mpi target)"
[[ -z $baseline || (-f $baseline && -x $baseline) ]] || die "--baseline: $baseline is not an executable file"
for s in $sizes; do [[ $s =~ ^[1-9][0-9]*$ && $s -ge 64 ]] || die "--sizes: '$s' is not a size >= 64"; done
for n in $nps; do [[ $n =~ ^(2|4|8|16)$ ]] || die "--np: '$n' is not 2, 4, 8 or 16"; done
[[ -n $sizes && -n $nps ]] || die "--sizes and --np need at least one value each"
[[ $frames =~ ^[1-9][0-9]*$ ]] || die "--frames: '$frames' is not a positive integer"
[[ $repeats =~ ^[1-9][0-9]*$ ]] || die "--repeats: '$repeats' is not a positive integer"
command -v mpirun >/dev/null || die "mpirun missing (apt-get install openmpi-bin)"
command -v python3 >/dev/null || die "python3 missing"
icet=$(realpath "$icet") ours=$(realpath "$ours")
[[ -n $baseline ]] && baseline=$(realpath "$baseline")
mkdir -p "$work"/raw "$work"/scenarios "$work"/cache || die "cannot create $work"
work=$(realpath "$work")
out=${out:-$work/icet-bench.json}

mpi=(mpirun --oversubscribe)
((EUID == 0)) && mpi+=(--allow-run-as-root)

# The scenarios (outside the repository): ours at each size, dense and sparse.
scenario() { # scenario DENSITY SIZE -> path
  local f=$work/scenarios/$1-$2.toml px
  if [[ $1 == dense ]]; then px=$(python3 -c "print(0.6 * 512 / $2)"); else px=0.0; fi
  cat >"$f" <<EOF
# bench/icet.sh: the $1 job at $2 x $2 (see the script's header)
[scene]
volume = "belly-v3"
transfer_function = "ct-soft-tissue"
screen = [$2, $2]
views = 2
elevation_deg = 30.0
pixel_size = $px
step = 1.0

[run]
n = [2]
methods = ["BS"]
platform = "myrinet2000"
EOF
  echo "$f"
}

ours_methods() { # ours_methods DENSITY NP [REPEATS]: each method REPEATS times (default 1)
  local codec=BR-RLE list='' m i
  [[ $1 == dense ]] && codec=none-raw
  for m in "bswap-block-$codec" "radixk$2-$codec"; do
    for ((i = 0; i < ${3:-1}; ++i)); do list+=${list:+,}$m; done
  done
  echo "$list"
}

run_icet() { # run_icet LOG SIZE NP ARGS...
  local log=$1 s=$2 n=$3; shift 3
  "${mpi[@]}" -np "$n" "$icet" -width "$s" -height "$s" SimpleTiming "$@" -frames "$frames" \
    -seed 27 >"$log" 2>&1 || die "IceT failed: $(tail -n 3 "$log" | tr '\n' ' ')(log $log)"
  grep -q '^LOG,' "$log" || die "IceT printed no LOG line (log $log)"
}

prefix=() # run_ours under it: `nice -n 19` while rendering, nothing while measuring
run_ours() { # run_ours PROGRAM JSON LOG SCENARIO NP METHODS
  "${prefix[@]}" "${mpi[@]}" -np "$5" "$1" "$4" --methods "$6" --cache-dir "$work/cache" --out "$2" \
    --quiet >"$3" 2>&1 || die "$1 failed: $(tail -n 3 "$3" | tr '\n' ' ')(log $3)"
}

echo "icet.sh: rendering what the cache lacks (not timed, nice 19)" >&2
prefix=(nice -n 19)
for s in $sizes; do
  for n in $nps; do
    for d in dense sparse; do
      run_ours "$ours" "$work/raw/warm-$d-$s-$n.json" "$work/raw/warm-$d-$s-$n.log" \
        "$(scenario $d "$s")" "$n" "$(ours_methods $d "$n")"
    done
  done
done

prefix=()

# The measured run: per size, np and density, IceT (no collect), ours, the baseline, IceT
# (collect), one after the other; the load average is recorded before each job.
manifest=$work/raw/manifest.tsv
: >"$manifest"
for s in $sizes; do
  for n in $nps; do
    for d in dense sparse; do
      dense_flag=()
      [[ $d == dense ]] && dense_flag=(-dense-images)
      load=$(cut -d' ' -f1 /proc/loadavg)
      echo "icet.sh: $d ${s}^2 np $n (load $load)" >&2
      for sched in bswap radixk; do
        run_icet "$work/raw/icet-$d-$s-$n-$sched.log" "$s" "$n" -transparent "${dense_flag[@]}" \
          "-$sched" -no-collect
      done
      run_ours "$ours" "$work/raw/ours-$d-$s-$n.json" "$work/raw/ours-$d-$s-$n.log" \
        "$work/scenarios/$d-$s.toml" "$n" "$(ours_methods $d "$n" "$repeats")"
      if [[ -n $baseline ]]; then
        run_ours "$baseline" "$work/raw/baseline-$d-$s-$n.json" "$work/raw/baseline-$d-$s-$n.log" \
          "$work/scenarios/$d-$s.toml" "$n" "$(ours_methods $d "$n" "$repeats")"
      fi
      for sched in bswap radixk; do
        run_icet "$work/raw/icet-collect-$d-$s-$n-$sched.log" "$s" "$n" -transparent \
          "${dense_flag[@]}" "-$sched"
      done
      printf '%s\t%s\t%s\t%s\n' "$s" "$n" "$d" "$load" >>"$manifest"
    done
  done
done

python3 - "$work" "$out" "$frames" "$repeats" "$icet" "$ours" "$label" "$command_line" \
  "$baseline" <<'PY'
import hashlib, json, os, platform, statistics, subprocess, sys

work, out, frames, repeats, icet, ours, label, command_line, baseline = sys.argv[1:]
raw = os.path.join(work, "raw")

def stats(xs):
    xs = sorted(xs)
    q = statistics.quantiles(xs, n=4, method="inclusive") if len(xs) > 1 else [xs[0]] * 3
    return {"n": len(xs), "median_ms": statistics.median(xs), "p25_ms": q[0], "p75_ms": q[2],
            "min_ms": xs[0], "max_ms": xs[-1]}

def icet_log(path):
    # SimpleTiming's LOG lines (rank 0: per frame, each time the maximum over ranks)
    rows = []
    for line in open(path):
        if line.startswith("LOG,"):
            f = line.rstrip("\n").split(",")
            rows.append({"frame": int(f[15]), "frame_ms": 1e3 * float(f[25]),
                         "bytes_sent": int(f[24]), "blend_ms": 1e3 * float(f[19]),
                         "compress_ms": 1e3 * float(f[17]), "collect_ms": 1e3 * float(f[22])})
    t = [r["frame_ms"] for r in rows]
    return {"frames_ms": t, **stats(t),
            "first_frame_ms": t[0], "median_without_first_3_ms":
                statistics.median(t[3:]) if len(t) > 3 else None,
            "bytes_sent_per_frame_median": statistics.median(r["bytes_sent"] for r in rows),
            "blend_ms_median": statistics.median(r["blend_ms"] for r in rows),
            "compress_ms_median": statistics.median(r["compress_ms"] for r in rows)}

def ours_runs(who, d, s, n, method):
    t, parts, nbytes, blank = [], {k: [] for k in ("cpy", "syn", "com", "cal", "fin")}, [], []
    doc = json.load(open(os.path.join(raw, f"{who}-{d}-{s}-{n}.json")))
    for case in (c for c in doc["cases"] if c["method"] == method):
        for v in case["per_view"]:
            p = v["breakdown_ms_per_proc"]
            t.append(max(x["all"] for x in p))
            for k in parts:
                parts[k].append(sum(x[k] for x in p) / len(p))
            nbytes.append(v["wire_bytes_sent_total"])
            blank.append(v["nonblank_p0_mean"])
    return {"method": method, "frames_ms": t, **stats(t),
            "parts_median_ms_rank_mean": {k: statistics.median(x) for k, x in parts.items()},
            "bytes_sent_per_frame_median": statistics.median(nbytes),
            "nonblank_subimage_pixels_mean": statistics.mean(blank)}

def sh(*cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
    except Exception:
        return ""

lscpu = {l.split(":", 1)[0].strip(): l.split(":", 1)[1].strip()
         for l in sh("lscpu").splitlines() if ":" in l}
jobs = []
for line in open(os.path.join(raw, "manifest.tsv")):
    s, n, d, load = line.split()
    s, n = int(s), int(n)
    for sched, method in (("bswap", None), ("radixk", None)):
        codec = "none-raw" if d == "dense" else "BR-RLE"
        method = f"bswap-block-{codec}" if sched == "bswap" else f"radixk{n}-{codec}"
        ice = icet_log(os.path.join(raw, f"icet-{d}-{s}-{n}-{sched}.log"))
        icec = icet_log(os.path.join(raw, f"icet-collect-{d}-{s}-{n}-{sched}.log"))
        me = ours_runs("ours", d, s, n, method)
        base = ours_runs("baseline", d, s, n, method) if baseline else None
        jobs.append({"size": s, "np": n, "oversubscribed": n > os.cpu_count(), "density": d,
                     "schedule": "binary swap" if sched == "bswap" else "radix-k",
                     "load_average_1min_before": float(load),
                     "icet": {"options": f"-transparent{' -dense-images' if d == 'dense' else ''}"
                                         f" -{sched} -no-collect", **ice},
                     "icet_collect": {"options": f"-transparent"
                                                 f"{' -dense-images' if d == 'dense' else ''}"
                                                 f" -{sched}", **icec},
                     "ours": me,
                     **({"baseline": base, "baseline_ratio": base["median_ms"] / ice["median_ms"]}
                        if base else {}),
                     "ratio": me["median_ms"] / ice["median_ms"],
                     "ratio_to_icet_collect": me["median_ms"] / icec["median_ms"]})

sha = hashlib.sha256(open(icet, "rb").read()).hexdigest()
doc = {"command": command_line, "frames_icet": int(frames), "repeats_ours": int(repeats),
       "machine": {"nproc": os.cpu_count(), "cpu": lscpu.get("Model name", ""),
                   "kernel": platform.release(), "mpirun": sh("mpirun", "--version").splitlines()[0]
                   if sh("mpirun", "--version") else ""},
       "icet_tests": {"path": icet, "sha256": sha, "label": label},
       "sortlast_mpi": {"path": ours, "code_version": json.load(open(os.path.join(
                            raw, f"ours-{jobs[0]['density']}-{jobs[0]['size']}-{jobs[0]['np']}.json")
                        )).get("code_version")},
       "baseline": {"path": baseline, "code_version": json.load(open(os.path.join(
                        raw, f"baseline-{jobs[0]['density']}-{jobs[0]['size']}-{jobs[0]['np']}.json")
                    )).get("code_version")} if baseline else None,
       "what_differs": [
           "scene: IceT's SimpleTiming composites a synthetic box volume split among the ranks, "
           "a random rotation per frame; ours the belly-v3 phantom (512 x 512 x 730) through "
           "ct-soft-tissue, 2 fixed views, k-d split",
           "IceT keeps its buffers from frame to frame (its first frames are slower: "
           "first_frame_ms); every sortlast-mpi frame is a new case (a new compositor and new "
           "message buffers from the heap), and its first frames in a process are cold too",
           "IceT's frame time is barrier to barrier around icetCompositeImage, the maximum over "
           "ranks; ours is T_all (T_cpy + T_syn + T_com + T_cal + T_fin) from a common time zero "
           "after a barrier, the same on every rank",
           "icet_collect adds the gather of the final image to rank 0; ours never gathers "
           "inside T_all",
           "sparse: IceT's sparsity is its box's projection (bytes_sent_per_frame), ours the "
           "phantom's; compare the bytes columns",
           "np above nproc is oversubscribed: both programs busy-poll in MPI, so those times "
           "measure the scheduler as much as the compositor"],
       "jobs": jobs}
with open(out + ".tmp", "w") as f:
    json.dump(doc, f, indent=2)
    f.write("\n")
os.replace(out + ".tmp", out)

def ms(x):
    return f"{x['median_ms']:.2f} [{x['p25_ms']:.2f}, {x['p75_ms']:.2f}] ({x['n']})"

b_head = " baseline T_all ms | baseline / IceT |" if baseline else ""
print("| size | np | images | schedule | IceT ms (no collect) | IceT bytes/frame | "
      "sortlast-mpi T_all ms | ours bytes/frame | ours / IceT |" + b_head +
      " IceT ms (collect) | ours / IceT collect | load |")
print("|---" * (12 + (2 if baseline else 0)) + "|")
for j in jobs:
    b_cols = (f" {ms(j['baseline'])} | {j['baseline_ratio']:.2f} |" if baseline else "")
    print(f"| {j['size']}^2 | {j['np']}{' (oversubscribed)' if j['oversubscribed'] else ''} "
          f"| {j['density']} | {j['schedule']} | {ms(j['icet'])} "
          f"| {j['icet']['bytes_sent_per_frame_median'] / 1e6:.2f} MB | {ms(j['ours'])} "
          f"| {j['ours']['bytes_sent_per_frame_median'] / 1e6:.2f} MB | {j['ratio']:.2f} |"
          f"{b_cols} {ms(j['icet_collect'])} | {j['ratio_to_icet_collect']:.2f} "
          f"| {j['load_average_1min_before']:.2f} |")
print("\nmedian [p25, p75] (frames); ours: " + ", ".join(
    sorted({j['ours']['method'] for j in jobs})) + f"; results in {out}")
PY
