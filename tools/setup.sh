#!/usr/bin/env bash
# Installs every Debian package sortlast needs to build, test, benchmark and plot.
# Idempotent: packages already present are left alone; safe to run on every CI start.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  clang libclang-rt-14-dev  # the sanitizer pass and the libFuzzer targets (tools/test.sh)
  clang-format clang-tidy   # tools/lint.sh (the first step of tools/test.sh)
  libsimgrid-dev          # SimGrid 3.32: the discrete-event engine (found via pkg-config)
  libfmt-dev              # formatting
  libboost-graph-dev      # task-graph model (dag)
  catch2                  # Catch2 v2 unit tests
  libtomlplusplus-dev     # scenario files
  libcli11-dev            # command line
  nlohmann-json3-dev      # results files
  libpng-dev              # PNG images
  zlib1g-dev              # gzip NRRD and compressed MetaImage volumes; the zlib codec
  liblz4-dev              # the LZ4 codec (methods ...-LZ4)
  libeigen3-dev           # Eigen: calibration's least squares and SVD
  libdcmtk-dev            # DCMTK: DICOM series (kernels/scene/io/dicom_io.cpp)
  libgdcm-dev libgdcm-tools  # GDCM: the tests' DICOM slices, a second implementation; gdcmdump
  libnifti2-dev           # NIfTI-1/2 volumes (kernels/scene/io/nifti_io.cpp)
  python3-pydicom         # a real CT series (its test files) and the DICOM test's oracle
  libopenmpi-dev openmpi-bin  # Open MPI: build/sortlast-mpi and its tests (mpirun)
  slurm-wlm munge         # the slurm test: a one-node Slurm on this machine (tools/slurm/local-cluster.sh)
  libpmix-dev             # libpmix.so for Slurm's PMIx plugin: srun --mpi=pmix starts Open MPI ranks
  libbenchmark-dev        # Google Benchmark (build/sortlast-bench)
  python3-matplotlib      # plots
  python3-jsonschema      # tests/support/check_chrome_trace.py: the Trace Event Format schema
  time jq                 # bench/live_case.sh: GNU time (peak RSS, page faults) and its JSON
  linux-perf              # tools/perf.sh: the profiles in docs/performance.md
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
