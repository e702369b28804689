#include "scene/io/volume_io.hpp"

#include "scene/io/voxel_decode.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace sortlast {

VoxelType parse_voxel_type(const std::string& name) {
  if (name == "uint8") return VoxelType::U8;
  if (name == "uint16") return VoxelType::U16;
  if (name == "int16") return VoxelType::I16;
  if (name == "float32") return VoxelType::F32;
  throw std::invalid_argument(
      fmt::format("voxel type '{}': expected uint8, uint16, int16 or float32", name));
}

const char* voxel_type_name(VoxelType type) {
  switch (type) {
  case VoxelType::U8:
    return "uint8";
  case VoxelType::U16:
    return "uint16";
  case VoxelType::I16:
    return "int16";
  case VoxelType::F32:
    return "float32";
  }
  return "?";
}

Endian parse_endian(const std::string& name) {
  if (name == "little") return Endian::Little;
  if (name == "big") return Endian::Big;
  throw std::invalid_argument(fmt::format("endianness '{}': expected little or big", name));
}

Volume load_raw(const RawSpec& spec) {
  const auto dims = detail::checked_dims(spec.file, "dims",
                                         {spec.dims[0], spec.dims[1], spec.dims[2]}, spec.type);
  const std::uint64_t size = detail::regular_file_size(spec.file);
  std::ifstream in(spec.file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open volume file", spec.file));
  const auto bytes = detail::read_payload(in, spec.file, size, false, dims, spec.type);
  return detail::decode_voxels(spec.file, bytes, dims, spec.type, spec.endian, spec.value_max,
                               spec.spacing);
}

std::string volume_file_format(const std::string& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return "dicom";
  std::string name = std::filesystem::path(file).filename().string();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (ends_with(".nrrd") || ends_with(".nhdr")) return "nrrd";
  if (ends_with(".mha") || ends_with(".mhd")) return "metaimage";
  if (ends_with(".nii") || ends_with(".nii.gz") || ends_with(".hdr")) return "nifti";
  return "";
}

Volume load_volume_file(const std::string& file, float value_max) {
  const std::string format = volume_file_format(file);
  if (format == "dicom") return load_dicom_series(file, value_max);
  if (format == "nrrd") return load_nrrd(file, value_max);
  if (format == "metaimage") return load_metaimage(file, value_max);
  if (format == "nifti") return load_nifti(file, value_max);
  throw std::runtime_error(fmt::format(
      "{}: unknown volume file extension (expected .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz, "
      ".hdr, or a DICOM series' directory)",
      file));
}

} // namespace sortlast
