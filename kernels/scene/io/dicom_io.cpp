// A DICOM series (a directory of single-frame slices, or one multi-frame file) through GDCM,
// which parses the data sets and decodes every transfer syntax it knows (JPEG, JPEG 2000, RLE,
// deflate). This file only decides what makes one volume of the slices:
// - one series (Series Instance UID), one grid (rows, columns, pixel format, orientation);
// - slices in order of their position along the slice normal (Image Position (Patient) against
//   the cross product of Image Orientation (Patient)), not of their file names or instance
//   numbers, which scanners do not keep in order;
// - the slice step from those positions, uniform within 1 % of the median step (a gap, e.g. a
// missing slice, or a
//   tilted-gantry series is refused, not stretched); Slice Thickness only where there is one
//   slice, since thickness and step differ on overlapping reconstructions;
// - one rescale slope and intercept for every slice (CT's HU map), composed with the stored
//   value map of volume.hpp.
#include "scene/io/volume_io.hpp"
#include "scene/io/voxel_decode.hpp"

#include <gdcmAttribute.h>
#include <gdcmDirectory.h>
#include <gdcmImageReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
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

VoxelType dicom_voxel_type(const std::string& file, const gdcm::Image& img) {
  const gdcm::PixelFormat& pf = img.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1)
    throw std::runtime_error(
        fmt::format("{}: {} samples per pixel: expected a grey-scale (MONOCHROME2) image", file,
                    pf.GetSamplesPerPixel()));
  const auto pi = img.GetPhotometricInterpretation();
  if (pi != gdcm::PhotometricInterpretation::MONOCHROME2)
    throw std::runtime_error(fmt::format("{}: photometric interpretation {}: expected MONOCHROME2",
                                         file, pi.GetString()));
  switch (pf.GetScalarType()) {
  case gdcm::PixelFormat::UINT8:
    return VoxelType::U8;
  case gdcm::PixelFormat::UINT16:
    return VoxelType::U16;
  case gdcm::PixelFormat::INT16:
    return VoxelType::I16;
  default:
    throw std::runtime_error(
        fmt::format("{}: pixel format {} ({} bits allocated): expected uint8, uint16 or int16",
                    file, pf.GetScalarTypeAsString(), pf.GetBitsAllocated()));
  }
}

Vec3 normal_of(const std::array<double, 6>& o) {
  return {o[1] * o[5] - o[2] * o[4], o[2] * o[3] - o[0] * o[5], o[0] * o[4] - o[1] * o[3]};
}

Slice read_slice(const std::string& file, gdcm::ImageReader& reader) {
  reader.SetFileName(file.c_str());
  if (!reader.Read())
    throw std::runtime_error(
        fmt::format("{}: not a DICOM image GDCM can read (a series directory holds only "
                    "its slices, and DICOMDIR)",
                    file));
  const gdcm::Image& img = reader.GetImage();
  Slice s;
  s.file = file;
  gdcm::StringFilter sf;
  sf.SetFile(reader.GetFile());
  s.series = sf.ToString(gdcm::Tag(0x0020, 0x000e));
  s.columns = img.GetDimension(0);
  s.rows = img.GetDimension(1);
  s.frames = img.GetNumberOfDimensions() > 2 ? img.GetDimension(2) : 1;
  s.type = dicom_voxel_type(file, img);
  for (int i = 0; i < 3; ++i)
    s.position[std::size_t(i)] = img.GetOrigin(unsigned(i));
  for (int i = 0; i < 6; ++i)
    s.orientation[std::size_t(i)] = img.GetDirectionCosines(unsigned(i));
  s.spacing_x = img.GetSpacing(0);
  s.spacing_y = img.GetSpacing(1);
  if (s.frames > 1) s.spacing_z = img.GetSpacing(2);
  gdcm::Attribute<0x0018, 0x0050> thickness{};
  if (reader.GetFile().GetDataSet().FindDataElement(thickness.GetTag())) {
    thickness.SetFromDataSet(reader.GetFile().GetDataSet());
    s.thickness = thickness.GetValue();
  }
  s.slope = img.GetSlope();
  s.intercept = img.GetIntercept();
  const Vec3 n = normal_of(s.orientation);
  s.along_normal = s.position[0] * n[0] + s.position[1] * n[1] + s.position[2] * n[2];
  return s;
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
    if (b.columns != a.columns || b.rows != a.rows)
      refuse("the image size", fmt::format("{} x {}", a.columns, a.rows),
             fmt::format("{} x {}", b.columns, b.rows));
    if (b.type != a.type)
      refuse("the pixel format", voxel_type_name(a.type), voxel_type_name(b.type));
    if (b.frames != 1 || a.frames != 1)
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
  gdcm::Trace::SetDebug(false); // the library's messages go to stderr: ours say it in one line
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetError(false);
  gdcm::Directory listing;
  listing.Load(directory, false);
  std::vector<std::string> files;
  for (const std::string& f : listing.GetFilenames())
    if (name_of(f) != "DICOMDIR" && fs::is_regular_file(f, ec)) files.push_back(f);
  std::sort(files.begin(), files.end()); // a deterministic order for the messages
  if (files.empty())
    throw std::runtime_error(fmt::format("{}: no DICOM files in the directory", directory));

  std::vector<Slice> slices;
  for (const std::string& f : files) {
    // the geometry of every slice first; the pixels are decoded once the order and the size
    // are known and checked
    gdcm::ImageReader reader;
    slices.push_back(read_slice(f, reader));
  }
  check_same_grid(directory, slices);
  std::stable_sort(slices.begin(), slices.end(),
                   [](const Slice& a, const Slice& b) { return a.along_normal < b.along_normal; });
  const double step = slice_step(directory, slices);
  const Slice& first = slices.front();
  const long long nz = first.frames > 1 ? first.frames : static_cast<long long>(slices.size());
  const auto dims = detail::checked_dims(directory, "Rows x Columns x slices",
                                         {first.columns, first.rows, nz}, first.type);
  const std::size_t slice_bytes =
      std::size_t(detail::bytes_per_voxel(first.type)) * std::size_t(dims[0]) * dims[1];
  std::vector<unsigned char> bytes(slice_bytes * std::size_t(dims[2]));
  for (std::size_t k = 0; k < slices.size(); ++k) {
    gdcm::ImageReader reader;
    reader.SetFileName(slices[k].file.c_str());
    const std::size_t want = slice_bytes * std::size_t(slices[k].frames);
    if (!reader.Read() || reader.GetImage().GetBufferLength() != want ||
        !reader.GetImage().GetBuffer(reinterpret_cast<char*>(bytes.data() + k * slice_bytes)))
      throw std::runtime_error(fmt::format(
          "{}: cannot decode the pixel data (truncated, or a transfer syntax GDCM lacks)",
          slices[k].file));
  }
  const Spacing spacing{float(first.spacing_x), float(first.spacing_y), float(step)};
  // GDCM gives the pixels in this machine's byte order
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
