// The NIfTI and DICOM readers (kernels/scene/io/nifti_io.cpp, dicom_io.cpp) on files written in
// the test by each format's own library, against the NRRD of the same volume: the loaded
// volumes must be equal voxel for voxel, with the same spacing and value map, so every subimage
// rendered from them is too (cli.volume_formats checks the rendered image end to end). And one
// real series that a Debian package ships (python3-pydicom's test files), skipped without it.
#include "scene/io/volume_io.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/volume_writers.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nifti2_io.h>

using namespace sortlast;
using sortlast::testing::TempDir;

namespace volume_libraries_test {

// A volume with structure on every axis, so that a flipped or shuffled axis shows.
testing::Int16Volume sample_volume() {
  testing::Int16Volume v;
  v.dims = {11, 9, 7};
  v.spacing = {0.75, 0.5, 1.25};
  for (int k = 0; k < v.dims[2]; ++k)
    for (int j = 0; j < v.dims[1]; ++j)
      for (int i = 0; i < v.dims[0]; ++i)
        v.values.push_back(static_cast<std::int16_t>(-1000 + 37 * i + 101 * j * j + 211 * k));
  return v;
}

void require_equal(const Volume& a, const Volume& b) {
  REQUIRE(a.dims() == b.dims());
  REQUIRE(a.data() == b.data());
  REQUIRE(a.to_value() == b.to_value());
  REQUIRE(a.value_max() == b.value_max());
  for (int c = 0; c < 3; ++c)
    REQUIRE(a.spacing()[std::size_t(c)] == Approx(b.spacing()[std::size_t(c)]).epsilon(1e-6));
}

// The value of voxel (i, j, k) in the file's unit (HU).
double hu(const Volume& v, int i, int j, int k) {
  return v.to_value()(v.at(i, j, k));
}

} // namespace volume_libraries_test

using namespace volume_libraries_test;

TEST_CASE("a NIfTI file written by libnifti2 loads equal to its NRRD", "[volume_io][nifti]") {
  TempDir dir("nifti");
  const auto v = sample_volume();
  testing::write_nrrd(dir.file("v.nrrd"), v);
  const Volume nrrd = load_nrrd(dir.file("v.nrrd"));
  for (const char* name : {"v.nii", "v.nii.gz"}) {
    testing::write_nifti(dir.file(name), v);
    require_equal(load_nifti(dir.file(name)), nrrd);
    require_equal(load_volume_file(dir.file(name)), nrrd);
  }
  SECTION("spacing comes from the sform, not pixdim") {
    testing::write_nifti(dir.file("s.nii.gz"), v, true);
    require_equal(load_nifti(dir.file("s.nii.gz")), nrrd);
  }
}

TEST_CASE("NIfTI files that are not one volume of a known type are refused with the file",
          "[volume_io][nifti][bad]") {
  TempDir dir("nifti-bad");
  REQUIRE_THROWS_WITH(load_nifti(dir.write("junk.nii", std::string(400, 'x'))),
                      Catch::Contains("junk.nii: not a readable NIfTI"));
  REQUIRE_THROWS_WITH(load_nifti(dir.file("none.nii")), Catch::Contains("none.nii"));
  const std::int64_t dims4[8] = {4, 3, 3, 3, 5, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims4, NIFTI_TYPE_INT16, 1);
  nifti_set_filenames(nim, dir.file("t.nii").c_str(), 0, 1);
  nifti_image_write(nim);
  nifti_image_free(nim);
  REQUIRE_THROWS_WITH(load_nifti(dir.file("t.nii")),
                      Catch::Contains("t.nii: dim[4] = 5: expected one 3-D volume"));
  const std::int64_t dims3[8] = {3, 3, 3, 3, 1, 1, 1, 1};
  nim = nifti_make_new_nim(dims3, NIFTI_TYPE_FLOAT64, 1);
  nifti_set_filenames(nim, dir.file("d.nii").c_str(), 0, 1);
  nifti_image_write(nim);
  nifti_image_free(nim);
  REQUIRE_THROWS_WITH(load_nifti(dir.file("d.nii")),
                      Catch::Contains("d.nii: datatype 64 (FLOAT64): expected uint8"));
}

TEST_CASE("a DICOM series written by GDCM loads equal to its NRRD in slice order",
          "[volume_io][dicom]") {
  TempDir dir("dicom");
  const auto v = sample_volume();
  testing::write_nrrd(dir.file("v.nrrd"), v);
  const Volume nrrd = load_nrrd(dir.file("v.nrrd"));
  SECTION("int16 slices, shuffled names, positions decreasing with k") {
    testing::write_dicom_series(dir.file("s"), v);
    // positions decrease with k, so ascending along the normal (+z) is k reversed
    const Volume d = load_dicom_series(dir.file("s"));
    REQUIRE(d.dims() == nrrd.dims());
    for (int k = 0; k < 7; ++k)
      for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 11; ++i)
          REQUIRE(hu(d, i, j, k) == hu(nrrd, i, j, 6 - k));
  }
  SECTION("positions increasing with k: equal to the NRRD voxel for voxel") {
    testing::DicomSeriesOptions o;
    testing::Int16Volume flipped = v;
    // write slice k at z = first_z - k * dz with the data of slice 6 - k: sorted by z, the
    // volume is the original
    constexpr long kSlice = 99; // 11 x 9 voxels
    for (long k = 0; k < 7; ++k)
      std::copy(v.values.begin() + (6 - k) * kSlice, v.values.begin() + (7 - k) * kSlice,
                flipped.values.begin() + k * kSlice);
    testing::write_dicom_series(dir.file("f"), flipped, o);
    require_equal(load_dicom_series(dir.file("f")), nrrd);
    require_equal(load_volume_file(dir.file("f")), nrrd);
  }
  SECTION("uint16 storage with Rescale Intercept -1024 gives the same HU") {
    testing::DicomSeriesOptions o;
    o.unsigned_storage = true;
    testing::write_dicom_series(dir.file("u"), v, o);
    const Volume d = load_dicom_series(dir.file("u"));
    REQUIRE(d.to_value() == ValueMap{1.0, -1024.0});
    for (int k = 0; k < 7; ++k)
      REQUIRE(hu(d, 3, 4, k) == hu(nrrd, 3, 4, 6 - k));
  }
}

TEST_CASE("DICOM directories that are not one uniform series are refused naming the files",
          "[volume_io][dicom][bad]") {
  TempDir dir("dicom-bad");
  const auto v = sample_volume();
  namespace fs = std::filesystem;
  SECTION("two series in one directory") {
    const auto names = testing::write_dicom_series(dir.file("a"), v);
    testing::DicomSeriesOptions o;
    o.series_uid = "1.2.3.4";
    o.first_z = 300.0;
    testing::write_dicom_series(dir.file("b"), v, o);
    fs::copy_file(dir.file("b/" + names[2]), dir.file("a/other"));
    REQUIRE_THROWS_WITH(load_dicom_series(dir.file("a")),
                        Catch::Contains("mixed series: Series Instance UID is") &&
                            Catch::Contains("but 1.2.3.4 in other"));
  }
  SECTION("a missing slice") {
    const auto names = testing::write_dicom_series(dir.file("g"), v);
    fs::remove(dir.file("g/" + names[3]));
    REQUIRE_THROWS_WITH(load_dicom_series(dir.file("g")),
                        Catch::Contains("slice step 2.5000 mm") &&
                            Catch::Contains("expected uniformly spaced slices"));
  }
  SECTION("a file that is not DICOM") {
    testing::write_dicom_series(dir.file("n"), v);
    dir.write("n/notes.txt", "scanned on Tuesday");
    REQUIRE_THROWS_WITH(load_dicom_series(dir.file("n")),
                        Catch::Contains("notes.txt: not a DICOM file DCMTK can read"));
  }
  SECTION("an empty directory, and a file given for a directory") {
    fs::create_directories(dir.file("e"));
    REQUIRE_THROWS_WITH(load_dicom_series(dir.file("e")),
                        Catch::Contains("e: no DICOM files in the directory"));
    REQUIRE_THROWS_WITH(load_dicom_series(dir.write("f.dcm", "x")),
                        Catch::Contains("f.dcm: cannot open DICOM series: expected a directory"));
  }
}

// python3-pydicom's CT5N: five 16 x 16 CT slices of one series, files named against the slice
// order, 0.488281 mm pixels, 2.5 mm apart, Rescale Intercept -1024 (checked against pydicom's
// own reading in cli.dicom_real_series).
TEST_CASE("a real CT series shipped by python3-pydicom loads sorted by position",
          "[volume_io][dicom][pydicom]") {
  const std::string dir =
      "/usr/lib/python3/dist-packages/pydicom/data/test_files/dicomdirtests/98892001/CT5N";
  if (!std::filesystem::is_directory(dir)) {
    WARN("SKIPPED: " << dir << " not found (install python3-pydicom: tools/setup.sh)");
    return;
  }
  const Volume v = load_dicom_series(dir);
  REQUIRE(v.dims() == std::array<int, 3>{16, 16, 5});
  REQUIRE(v.spacing()[0] == Approx(0.488281));
  REQUIRE(v.spacing()[1] == Approx(0.488281));
  REQUIRE(v.spacing()[2] == Approx(2.5));
  REQUIRE(v.to_value().intercept == Approx(-32768.0 - 1024.0));
}
