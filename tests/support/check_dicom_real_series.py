#!/usr/bin/env python3
"""A real CT series, read by pydicom as the oracle, against sortlast's GDCM reader.

python3-pydicom ships dicomdirtests/98892001/CT5N: five CT slices of one series whose file
names run against the slice order. pydicom (an independent reader) gives the pixels, the
positions, Pixel Spacing and Rescale Slope/Intercept; this script sorts the slices by position
along the slice normal, writes them as a headerless raw volume with a scenario that carries the
spacing and the rescale, and a second scenario that names the series' directory. Both must
render to the same image: sortlast's reader sorts, scales and spaces the slices as pydicom's
reading says.

Usage: check_dicom_real_series.py SORTLAST OUT_DIR. Exit 77 (skipped) without pydicom/numpy.
"""
import filecmp
import json
import os
import subprocess
import sys

SERIES = "/usr/lib/python3/dist-packages/pydicom/data/test_files/dicomdirtests/98892001/CT5N"


def main():
    sortlast, out = sys.argv[1], sys.argv[2]
    try:
        import numpy as np
        import pydicom
    except ImportError as e:
        print(f"SKIPPED: {e} (tools/setup.sh installs python3-pydicom)")
        return 77
    if not os.path.isdir(SERIES):
        print(f"SKIPPED: {SERIES} not found (tools/setup.sh installs python3-pydicom)")
        return 77
    os.makedirs(out, exist_ok=True)
    slices = [pydicom.dcmread(os.path.join(SERIES, f)) for f in sorted(os.listdir(SERIES))]
    o = [float(x) for x in slices[0].ImageOrientationPatient]
    normal = (o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3])

    def along(ds):
        p = [float(x) for x in ds.ImagePositionPatient]
        return p[0] * normal[0] + p[1] * normal[1] + p[2] * normal[2]

    slices.sort(key=along)
    names = [os.path.basename(ds.filename) for ds in slices]
    if names == sorted(names):
        print("the series' file names already run in slice order: it would not test the sort")
        return 1
    step = (along(slices[-1]) - along(slices[0])) / (len(slices) - 1)
    dy, dx = (float(v) for v in slices[0].PixelSpacing)  # DICOM: row spacing, column spacing
    slope, intercept = float(slices[0].RescaleSlope), float(slices[0].RescaleIntercept)
    assert all(ds.PixelRepresentation == 1 and ds.BitsAllocated == 16 for ds in slices)
    volume = np.stack([ds.pixel_array.astype("<i2") for ds in slices])  # [z][row][column]
    volume.tofile(os.path.join(out, "oracle.raw"))
    nz, ny, nx = volume.shape
    common = ('[scene]\nvolume = "{kind}"\nscreen = [32, 32]\nviews = 2\nelevation_deg = 20.0\n'
              'transfer_function = "ct-soft-tissue"\n{extra}\n[run]\nn = [4]\n')
    with open(os.path.join(out, "oracle.toml"), "w") as f:
        f.write(common.format(kind="raw", extra=(
            f"rescale = [{slope!r}, {intercept!r}]\n\n[scene.raw]\nfile = \"oracle.raw\"\n"
            f"dims = [{nx}, {ny}, {nz}]\ntype = \"int16\"\nendian = \"little\"\n"
            f"spacing = [{dx!r}, {dy!r}, {step!r}]\n")))
    with open(os.path.join(out, "series.toml"), "w") as f:
        f.write(common.format(kind="dicom", extra=f"\n[scene.dicom]\ndirectory = \"{SERIES}\"\n"))
    reports = {}
    for name in ("oracle", "series"):
        run = subprocess.run([sortlast, "render", os.path.join(out, name + ".toml"), "--view", "1",
                              "--no-cache", "--png", os.path.join(out, name + ".png"),
                              "--json", os.path.join(out, name + ".json")],
                             capture_output=True, text=True)
        if run.returncode != 0:
            print(f"render {name} failed ({run.returncode}):\n{run.stdout}{run.stderr}")
            return 1
        with open(os.path.join(out, name + ".json")) as f:
            reports[name] = json.load(f)
    if reports["oracle"]["nonblank_final"] == 0:
        print("the oracle renders blank: the comparison would show nothing")
        return 1
    if not filecmp.cmp(os.path.join(out, "oracle.png"), os.path.join(out, "series.png"),
                       shallow=False):
        print("the DICOM series renders differently from pydicom's reading of it")
        return 1
    print(f"{nx} x {ny} x {nz} slices sorted by position ({', '.join(names)}), spacing "
          f"{dx} x {dy} x {step} mm, HU = {slope} * value + {intercept}: the same image "
          f"({reports['oracle']['nonblank_final']} non-blank pixels)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
