// A DICOM series (a directory of single-frame slices, or one multi-frame file) through DCMTK,
// which parses the data sets and decodes the transfer syntaxes it has codecs for (RLE, JPEG,
// JPEG-LS; deflate). DCMTK rather than GDCM because GDCM 3.0's Debian build asserts (aborts the
// process) on malformed files within a hundred fuzzer inputs (tests/fuzz/fuzz_volume.cpp),
// where DCMTK returns an error; GDCM still writes the tests' slices, so reader and writer are
// two implementations. This file only decides what makes one volume of the slices:
// - one series (Series Instance UID), one grid (rows, columns, pixel format, orientation);
// - slices in order of their position along the slice normal (Image Position (Patient) against
//   the cross product of Image Orientation (Patient)), not of their file names or instance
//   numbers, which scanners do not keep in order;
// - the slice step from those positions, uniform within 1 % of the median step (a gap, e.g. a
//   missing slice, or a tilted-gantry series is refused, not stretched); Slice Thickness only
//   where there is one slice, since thickness and step differ on overlapping reconstructions;
// - one rescale slope and intercept for every slice (CT's HU map), composed with the stored
//   value map of volume.hpp;
// - stored values of Bits Stored < Bits Allocated masked (unsigned) or sign-extended (signed),
//   as the standard defines them, so bits above them (overlays, padding) do not leak in.
#include "scene/io/volume_io.hpp"
#include "scene/io/voxel_decode.hpp"

#include <dcmtk/config/osconfig.h> // first, as DCMTK requires

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sortlast {

namespace {
using Vec3 = std::array<double, 3>;

struct Slice {
  std::string file;
  std::string series;
  unsigned columns = 0, rows = 0, frames = 1;
  unsigned bits_stored = 16;
  VoxelType type = VoxelType::U16;
  Vec3 position{};
  std::array<double, 6> orientation{};
  double spacing_x = 1, spacing_y = 1, spacing_z = 0, thickness = 0;
  double slope = 1, intercept = 0;
  double along_normal = 0; // position . normal, the sort key
};

std::string name_of(const std::string& f) {
  return std::filesystem::path(f).filename().string();
}

// The codecs and a silent logger, once: DCMTK's messages would go to stderr, ours say it in
// one line.
void init_dcmtk() {
  static const bool done = [] {
    OFLog::configure(OFLogger::OFF_LOG_LEVEL);
    DcmRLEDecoderRegistration::registerCodecs();
    DJDecoderRegistration::registerCodecs();
    DJLSDecoderRegistration::registerCodecs();
    return true;
  }();
  (void)done;
}

std::string text(DcmItem& ds, const DcmTagKey& tag) {
  OFString v;
  if (ds.findAndGetOFStringArray(tag, v).bad()) return {};
  return std::string(v.c_str());
}

Uint16 required_us(DcmItem& ds, const DcmTagKey& tag, const char* name, const std::string& file) {
  Uint16 v = 0;
  if (ds.findAndGetUint16(tag, v).bad())
    throw std::runtime_error(fmt::format("{}: no {}: expected a DICOM image", file, name));
  return v;
}

// `count` decimal values of a DS element, or nothing where it is absent or shorter.
bool decimals(DcmItem& ds, const DcmTagKey& tag, double* out, unsigned count) {
  for (unsigned i = 0; i < count; ++i) {
    Float64 v = 0;
    if (ds.findAndGetFloat64(tag, v, i).bad() || !std::isfinite(v)) return false;
    out[i] = v;
  }
  return true;
}

Vec3 normal_of(const std::array<double, 6>& o) {
  return {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
}

VoxelType dicom_voxel_type(const std::string& file, DcmItem& ds, unsigned& bits_stored) {
  const Uint16 spp = required_us(ds, DCM_SamplesPerPixel, "Samples per Pixel", file);
  if (spp != 1)
    throw std::runtime_error(fmt::format(
        "{}: {} samples per pixel: expected a grey-scale (MONOCHROME2) image", file, spp));
  const std::string pi = text(ds, DCM_PhotometricInterpretation);
  if (pi != "MONOCHROME2")
    throw std::runtime_error(
        fmt::format("{}: photometric interpretation '{}': expected MONOCHROME2", file, pi));
  const Uint16 allocated = required_us(ds, DCM_BitsAllocated, "Bits Allocated", file);
  Uint16 stored = allocated;
  ds.findAndGetUint16(DCM_BitsStored, stored);
  const Uint16 signed_ = required_us(ds, DCM_PixelRepresentation, "Pixel Representation", file);
  if ((allocated != 8 && allocated != 16) || stored < 1 || stored > allocated || signed_ > 1 ||
      (allocated == 8 && signed_ == 1))
    throw std::runtime_error(fmt::format(
        "{}: Bits Allocated {}, Bits Stored {}, Pixel Representation {}: expected 8-bit "
        "unsigned or 16-bit unsigned or signed pixels",
        file, allocated, stored, signed_));
  bits_stored = stored;
  if (allocated == 8) return VoxelType::U8;
  return signed_ ? VoxelType::I16 : VoxelType::U16;
}

// One file's geometry; `ff` keeps the data set, whose pixels are decoded later.
Slice read_slice(const std::string& file, DcmFileFormat& ff) {
  if (ff.loadFile(file.c_str()).bad())
    throw std::runtime_error(
        fmt::format("{}: not a DICOM file DCMTK can read (a series directory holds only "
                    "its slices, and DICOMDIR)",
                    file));
  DcmDataset& ds = *ff.getDataset();
  Slice s;
  s.file = file;
  s.series = text(ds, DCM_SeriesInstanceUID);
  s.columns = required_us(ds, DCM_Columns, "Columns", file);
  s.rows = required_us(ds, DCM_Rows, "Rows", file);
  Sint32 frames = 0; // DCMTK zeroes the value when the element is absent
  if (ds.findAndGetSint32(DCM_NumberOfFrames, frames).bad())
    frames = 1;
  else if (frames < 1)
    throw std::runtime_error(fmt::format("{}: Number of Frames {}: expected >= 1", file, frames));
  s.frames = unsigned(frames);
  s.type = dicom_voxel_type(file, ds, s.bits_stored);
  if (!decimals(ds, DCM_ImagePositionPatient, s.position.data(), 3))
    throw std::runtime_error(fmt::format(
        "{}: no Image Position (Patient): slices without positions cannot be ordered", file));
  if (!decimals(ds, DCM_ImageOrientationPatient, s.orientation.data(), 6))
    s.orientation = {1, 0, 0, 0, 1, 0};
  double spacing[2] = {1, 1}; // DICOM: row spacing (y), then column spacing (x)
  if (decimals(ds, DCM_PixelSpacing, spacing, 2)) {
    s.spacing_y = spacing[0];
    s.spacing_x = spacing[1];
  }
  if (!(s.spacing_x > 0) || !(s.spacing_y > 0) || s.spacing_x > 1e30 || s.spacing_y > 1e30)
    throw std::runtime_error(fmt::format("{}: Pixel Spacing {} x {}: expected positive sizes", file,
                                         s.spacing_y, s.spacing_x));
  decimals(ds, DCM_SliceThickness, &s.thickness, 1);
  if (s.frames > 1) decimals(ds, DCM_SpacingBetweenSlices, &s.spacing_z, 1);
  decimals(ds, DCM_RescaleSlope, &s.slope, 1);
  decimals(ds, DCM_RescaleIntercept, &s.intercept, 1);
  const Vec3 n = normal_of(s.orientation);
  s.along_normal = s.position[0] * n[0] + s.position[1] * n[1] + s.position[2] * n[2];
  return s;
}

// The slice's pixels, decoded to little-endian stored values (masked or sign-extended from
// Bits Stored), into `out` (exactly the slice's bytes).
void decode_pixels(const Slice& s, DcmFileFormat& ff, unsigned char* out, std::size_t bytes) {
  DcmDataset& ds = *ff.getDataset();
  auto refuse = [&](const char* why) {
    return std::runtime_error(fmt::format("{}: cannot decode the pixel data ({})", s.file, why));
  };
  if (ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr).bad() ||
      !ds.canWriteXfer(EXS_LittleEndianExplicit))
    throw refuse("a transfer syntax DCMTK has no decoder for, or a corrupt stream");
  if (s.type == VoxelType::U8) {
    const Uint8* p = nullptr;
    unsigned long count = 0;
    if (ds.findAndGetUint8Array(DCM_PixelData, p, &count).bad() || !p || count < bytes)
      throw refuse("missing or shorter than Rows x Columns x frames");
    std::memcpy(out, p, bytes);
    return;
  }
  const Uint16* p = nullptr;
  unsigned long count = 0;
  if (ds.findAndGetUint16Array(DCM_PixelData, p, &count).bad() || !p || 2 * count < bytes)
    throw refuse("missing or shorter than Rows x Columns x frames");
  const unsigned shift = 16 - s.bits_stored;
  for (std::size_t i = 0; i < bytes / 2; ++i) {
    std::uint16_t v = p[i];
    if (s.type == VoxelType::I16) // sign-extend from bit bits_stored - 1
      v = std::uint16_t(std::int16_t(std::uint16_t(v << shift)) >> shift);
    else
      v = std::uint16_t(v & (0xffffu >> shift));
    out[2 * i] = static_cast<unsigned char>(v & 0xff);
    out[2 * i + 1] = static_cast<unsigned char>(v >> 8);
  }
}

// Every slice on the first one's grid and series; differences named with both files.
void check_same_grid(const std::string& dir, const std::vector<Slice>& slices) {
  const Slice& a = slices.front();
  for (const Slice& b : slices) {
    auto refuse = [&](const char* what, const std::string& va, const std::string& vb) {
      throw std::runtime_error(fmt::format("{}: mixed series: {} is {} in {} but {} in {}", dir,
                                           what, va, name_of(a.file), vb, name_of(b.file)));
    };
    if (b.series != a.series) refuse("Series Instance UID", a.series, b.series);
    if (b.bits_stored != a.bits_stored)
      refuse("Bits Stored", std::to_string(a.bits_stored), std::to_string(b.bits_stored));
    if (b.columns != a.columns || b.rows != a.rows)
      refuse("the image size", fmt::format("{} x {}", a.columns, a.rows),
             fmt::format("{} x {}", b.columns, b.rows));
    if (b.type != a.type)
      refuse("the pixel format", voxel_type_name(a.type), voxel_type_name(b.type));
    if (slices.size() > 1 && (b.frames != 1 || a.frames != 1))
      refuse("the frame count (one multi-frame file, or single-frame slices)",
             std::to_string(a.frames), std::to_string(b.frames));
    for (std::size_t i = 0; i < 6; ++i)
      if (std::abs(b.orientation[i] - a.orientation[i]) > 1e-4)
        refuse("Image Orientation (Patient)", fmt::format("{}", fmt::join(a.orientation, "\\")),
               fmt::format("{}", fmt::join(b.orientation, "\\")));
    if (std::abs(b.spacing_x - a.spacing_x) > 1e-6 * a.spacing_x ||
        std::abs(b.spacing_y - a.spacing_y) > 1e-6 * a.spacing_y)
      refuse("Pixel Spacing", fmt::format("{} x {}", a.spacing_x, a.spacing_y),
             fmt::format("{} x {}", b.spacing_x, b.spacing_y));
    if (b.slope != a.slope || b.intercept != a.intercept)
      refuse("Rescale Slope/Intercept", fmt::format("{}/{}", a.slope, a.intercept),
             fmt::format("{}/{}", b.slope, b.intercept));
  }
}

// The step between sorted slices: each within 1 % of the median step (so that a gap names the
// two slices around it), or refused. Returns the mean step, first to last.
double slice_step(const std::string& dir, const std::vector<Slice>& sorted) {
  if (sorted.size() == 1) {
    const Slice& s = sorted.front();
    if (s.frames > 1 && s.spacing_z > 0) return s.spacing_z;
    return s.thickness > 0 ? s.thickness : 1.0;
  }
  std::vector<double> steps;
  for (std::size_t i = 1; i < sorted.size(); ++i)
    steps.push_back(sorted[i].along_normal - sorted[i - 1].along_normal);
  std::vector<double> order = steps;
  std::nth_element(order.begin(), order.begin() + long(order.size() / 2), order.end());
  const double median = order[order.size() / 2];
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string a = name_of(sorted[i].file), b = name_of(sorted[i + 1].file);
    if (steps[i] <= 1e-6 * std::max(1.0, std::abs(median)))
      throw std::runtime_error(
          fmt::format("{}: {} and {} are at the same position ({:.4f} mm along the slice normal): "
                      "expected one slice per position (two series in one directory?)",
                      dir, a, b, sorted[i].along_normal));
    if (std::abs(steps[i] - median) > 0.01 * median)
      throw std::runtime_error(fmt::format(
          "{}: slice step {:.4f} mm between {} and {}, but {:.4f} mm between most slices: "
          "expected uniformly spaced slices (a missing slice?)",
          dir, steps[i], a, b, median));
  }
  return (sorted.back().along_normal - sorted.front().along_normal) / double(steps.size());
}
} // namespace

Volume load_dicom_series(const std::string& directory, float value_max) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw std::runtime_error(fmt::format(
        "{}: cannot open DICOM series: expected a directory of the series' slices", directory));
  init_dcmtk();
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(directory, ec))
    if (e.path().filename() != "DICOMDIR" && e.is_regular_file(ec))
      files.push_back(e.path().string());
  std::sort(files.begin(), files.end()); // a deterministic order for the messages
  if (files.empty())
    throw std::runtime_error(fmt::format("{}: no DICOM files in the directory", directory));

  // the geometry of every slice first, each file's data set kept (its pixels still encoded)
  // until the order and the size are known and checked
  std::vector<Slice> slices;
  std::vector<std::unique_ptr<DcmFileFormat>> data;
  for (const std::string& f : files) {
    data.push_back(std::make_unique<DcmFileFormat>());
    slices.push_back(read_slice(f, *data.back()));
  }
  check_same_grid(directory, slices);
  std::vector<std::size_t> order(slices.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return slices[a].along_normal < slices[b].along_normal;
  });
  std::vector<Slice> sorted;
  sorted.reserve(order.size());
  for (std::size_t i : order)
    sorted.push_back(slices[i]);
  slices = std::move(sorted);
  const double step = slice_step(directory, slices);
  const Slice& first = slices.front();
  const long long nz = first.frames > 1 ? first.frames : static_cast<long long>(slices.size());
  const auto dims = detail::checked_dims(directory, "Rows x Columns x slices",
                                         {first.columns, first.rows, nz}, first.type);
  const std::size_t slice_bytes =
      std::size_t(detail::bytes_per_voxel(first.type)) * std::size_t(dims[0]) * dims[1];
  std::vector<unsigned char> bytes(slice_bytes * std::size_t(dims[2]));
  for (std::size_t k = 0; k < slices.size(); ++k)
    decode_pixels(slices[k], *data[order[k]], bytes.data() + k * slice_bytes,
                  slice_bytes * std::size_t(slices[k].frames));
  const Spacing spacing{float(first.spacing_x), float(first.spacing_y), float(step)};
  Volume v =
      detail::decode_voxels(directory, bytes, dims, first.type, Endian::Little, value_max, spacing);
  if (first.slope != 1.0 || first.intercept != 0.0) {
    if (!std::isfinite(first.slope) || first.slope == 0.0 || !std::isfinite(first.intercept))
      throw std::runtime_error(fmt::format("{}: Rescale Slope/Intercept {}/{}: expected a "
                                           "non-zero finite slope and a finite intercept",
                                           first.file, first.slope, first.intercept));
    v.set_to_value(v.to_value().then({first.slope, first.intercept}));
  }
  return v;
}

} // namespace sortlast
