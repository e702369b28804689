#pragma once
// Writing one int16 volume (values as in the file, e.g. HU) in the formats sortlast reads, each
// with its own library's writer where one exists: NIfTI with libnifti2, DICOM slices with GDCM.
// NRRD has no library among the dependencies; its header is a few lines of text.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sortlast::testing {

struct Int16Volume {
  std::array<int, 3> dims{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::vector<std::int16_t> values; // x fastest, then y, then z
};

void write_nrrd(const std::string& file, const Int16Volume& v);

// `sform`: the spacing in the sform (code 1, with a rotation about z) and a wrong pixdim, so
// that a reader taking pixdim is caught; else in the qform (code 1) and pixdim.
void write_nifti(const std::string& file, const Int16Volume& v, bool sform = false);

struct DicomSeriesOptions {
  std::string series_uid = "1.2.826.0.1.3680043.2.1125.1.1";
  bool unsigned_storage = false; // uint16 stored values with Rescale Intercept -1024
  bool shuffled_names = true;    // file names in no relation to the slice order
  double first_z = 100.0;        // slice k at z = first_z - k * spacing (decreasing)
};
// One file per slice in `dir` (created); returns the file names in slice order.
std::vector<std::string> write_dicom_series(const std::string& dir, const Int16Volume& v,
                                            const DicomSeriesOptions& options = {});

} // namespace sortlast::testing
