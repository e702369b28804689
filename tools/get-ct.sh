#!/usr/bin/env bash
# Makes a real head CT available without the project's shared data: installs Debian's
# invesalius-examples (GPL-2; as root, or via sudo; idempotent) and converts its example
# project Cranium.inv3 ("ProMED CT 0051": a gzip tar holding matrix.dat, a raw int16 array in
# Hounsfield units, and main.plist with its shape, spacing and type) to a gzip NRRD that
# `volume = "nrrd"` scenes read, e.g. scenarios/cranium-ct.toml with file = "../data/cranium-ct.nrrd".
#   tools/get-ct.sh [OUT.nrrd]     (default: data/cranium-ct.nrrd)
# A DICOM example: python3-pydicom ships a real CT series among its test files (five 16 x 16
# slices, 0.49 mm pixels 2.5 mm apart, files named against the slice order); --dicom installs it
# and copies the series as it is to DIR, which scenarios/dicom-ct5n.toml reads:
#   tools/get-ct.sh --dicom [DIR]  (default: data/ct5n-dicom)
set -euo pipefail
install_package() {
  dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed" && return 0
  local SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "get-ct: installing $1"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "$1"
}
if [ "${1:-}" = "--dicom" ]; then
  dir=${2:-data/ct5n-dicom}
  series=/usr/lib/python3/dist-packages/pydicom/data/test_files/dicomdirtests/98892001/CT5N
  install_package python3-pydicom
  [ -d "$series" ] || { echo "get-ct: $series not found after installing python3-pydicom" >&2; exit 1; }
  mkdir -p "$dir"
  cp "$series"/* "$dir"/
  echo "get-ct: the CT5N series ($(ls "$dir" | wc -l) slices) in $dir: build/sortlast render scenarios/dicom-ct5n.toml --png ct5n.png"
  exit 0
fi
out=${1:-data/cranium-ct.nrrd}
inv3=/usr/share/doc/invesalius-examples/examples/Cranium.inv3

if ! dpkg-query -W -f='${Status}' invesalius-examples 2>/dev/null | grep -q "install ok installed"; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "get-ct: installing invesalius-examples (about 60 MB)"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends invesalius-examples
fi
[ -f "$inv3" ] || { echo "get-ct: $inv3 not found after installing invesalius-examples" >&2; exit 1; }

mkdir -p "$(dirname "$out")"
# python3's standard library only (tarfile, plistlib, gzip); writes to a temporary file first,
# so a failed conversion leaves no half-written NRRD behind
python3 - "$inv3" "$out" <<'PY'
import gzip, os, plistlib, sys, tarfile

inv3, out = sys.argv[1], sys.argv[2]
with tarfile.open(inv3, "r:gz") as tar:
    members = {os.path.basename(m.name): m for m in tar.getmembers() if m.isfile()}
    main = plistlib.loads(tar.extractfile(members["main.plist"]).read())
    matrix = main["matrix"]
    data = tar.extractfile(members[matrix["filename"]]).read()

if matrix["dtype"] != "int16":
    sys.exit(f"get-ct: {inv3}: matrix dtype {matrix['dtype']}, expected int16")
nz, ny, nx = matrix["shape"]  # numpy C order: x varies fastest
sx, sy, sz = main["spacing"]
if len(data) != 2 * nx * ny * nz:
    sys.exit(f"get-ct: {inv3}: matrix.dat holds {len(data)} bytes, shape {nx} x {ny} x {nz} "
             f"int16 needs {2 * nx * ny * nz}")
# InVesalius writes the array with numpy in the machine's byte order: little-endian on the
# platforms Debian builds it for (amd64, arm64, ...)
header = (
    "NRRD0004\n"
    f"# Head CT '{main.get('name', 'Cranium')}', InVesalius 3 example project "
    "(Debian package invesalius-examples)\n"
    "type: int16\n"
    "dimension: 3\n"
    "space: left-posterior-superior\n"
    f"sizes: {nx} {ny} {nz}\n"
    f"space directions: ({sx:.7g},0,0) (0,{sy:.7g},0) (0,0,{sz:.7g})\n"
    "space origin: (0,0,0)\n"
    "kinds: domain domain domain\n"
    "endian: little\n"
    "encoding: gzip\n"
    "\n"
)
tmp = out + ".tmp"
with open(tmp, "wb") as f:
    f.write(header.encode())
    f.write(gzip.compress(data, compresslevel=9, mtime=0))  # mtime 0: same bytes every run
os.replace(tmp, out)
print(f"get-ct: wrote {out}: {nx} x {ny} x {nz} int16 HU, spacing {sx:.7g} x {sy:.7g} x {sz:.7g} mm")
PY
