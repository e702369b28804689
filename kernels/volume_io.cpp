#include "volume_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace sortlast {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// Reads exactly dims-many voxels from `in` (positioned at the data) into a volume.
Volume read_voxels(std::istream& in, const std::string& file, std::array<int, 3> dims,
                   VoxelType type, Endian endian, float value_max, std::uint64_t available) {
  for (int d : dims)
    if (d < 1)
      throw std::runtime_error(fmt::format("{}: dimensions {} x {} x {} must all be >= 1", file,
                                           dims[0], dims[1], dims[2]));
  const std::uint64_t bytes_per = type == VoxelType::U8 ? 1 : 2;
  const std::uint64_t need =
      bytes_per * std::uint64_t(dims[0]) * std::uint64_t(dims[1]) * std::uint64_t(dims[2]);
  if (available != need)
    throw std::runtime_error(fmt::format(
        "{}: holds {} bytes of voxel data, {} x {} x {} {} voxels need {}", file, available,
        dims[0], dims[1], dims[2], type == VoxelType::U8 ? "uint8" : "uint16", need));
  if (value_max <= 0.0f) value_max = type == VoxelType::U8 ? 255.0f : 65535.0f;
  Volume v(dims[0], dims[1], dims[2], value_max);
  std::vector<unsigned char> buf(static_cast<std::size_t>(need));
  if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(need)))
    throw std::runtime_error(fmt::format("{}: could not read {} bytes of voxel data", file, need));
  auto& data = v.data();
  if (type == VoxelType::U8) {
    std::copy(buf.begin(), buf.end(), data.begin());
  } else {
    for (std::size_t i = 0; i < data.size(); ++i) {
      const unsigned lo = buf[2 * i + (endian == Endian::Little ? 0 : 1)];
      const unsigned hi = buf[2 * i + (endian == Endian::Little ? 1 : 0)];
      data[i] = static_cast<std::uint16_t>(lo | (hi << 8));
    }
  }
  return v;
}

std::ifstream open_binary(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open volume file", file));
  return in;
}
} // namespace

VoxelType parse_voxel_type(const std::string& name) {
  if (name == "uint8") return VoxelType::U8;
  if (name == "uint16") return VoxelType::U16;
  throw std::invalid_argument(fmt::format("voxel type '{}': expected uint8 or uint16", name));
}

Endian parse_endian(const std::string& name) {
  if (name == "little") return Endian::Little;
  if (name == "big") return Endian::Big;
  throw std::invalid_argument(fmt::format("endianness '{}': expected little or big", name));
}

Volume load_raw(const RawSpec& spec) {
  std::ifstream in = open_binary(spec.file);
  const auto size = static_cast<std::uint64_t>(std::filesystem::file_size(spec.file));
  return read_voxels(in, spec.file, spec.dims, spec.type, spec.endian, spec.value_max, size);
}

Volume load_nrrd(const std::string& file, float value_max) {
  std::ifstream in = open_binary(file);
  std::string line;
  if (!std::getline(in, line) || line.rfind("NRRD000", 0) != 0)
    throw std::runtime_error(fmt::format("{}: not a NRRD file (no NRRD000x magic line)", file));
  std::string type, encoding = "raw", endian = "little", data_file;
  std::array<int, 3> dims{0, 0, 0};
  int dimension = 0;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) break; // end of header: attached data follows
    if (line[0] == '#') continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos || (line.size() > colon + 1 && line[colon + 1] == '='))
      continue; // key:=value
    std::string key = trim(line.substr(0, colon));
    std::transform(key.begin(), key.end(), key.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    const std::string value = trim(line.substr(colon + 1));
    if (key == "type")
      type = value;
    else if (key == "dimension")
      dimension = std::atoi(value.c_str());
    else if (key == "sizes") {
      std::istringstream ss(value);
      for (int& d : dims)
        ss >> d;
    } else if (key == "encoding")
      encoding = value;
    else if (key == "endian")
      endian = value;
    else if (key == "data file" || key == "datafile")
      data_file = value;
  }
  if (dimension != 3)
    throw std::runtime_error(fmt::format("{}: dimension is {}, expected 3", file, dimension));
  VoxelType vt;
  if (type == "uchar" || type == "unsigned char" || type == "uint8" || type == "uint8_t")
    vt = VoxelType::U8;
  else if (type == "ushort" || type == "unsigned short" || type == "uint16" || type == "uint16_t" ||
           type == "unsigned short int")
    vt = VoxelType::U16;
  else
    throw std::runtime_error(fmt::format(
        "{}: type '{}' not supported (expected an unsigned 8- or 16-bit type)", file, type));
  if (encoding != "raw")
    throw std::runtime_error(
        fmt::format("{}: encoding '{}' not supported (only raw)", file, encoding));
  const Endian e = endian == "big" ? Endian::Big : Endian::Little;
  if (endian != "big" && endian != "little")
    throw std::runtime_error(fmt::format("{}: endian '{}': expected little or big", file, endian));
  if (!data_file.empty()) {
    const auto path = (std::filesystem::path(file).parent_path() / data_file).string();
    std::ifstream data = open_binary(path);
    return read_voxels(data, path, dims, vt, e, value_max, std::filesystem::file_size(path));
  }
  const auto pos = static_cast<std::uint64_t>(in.tellg());
  const auto size = static_cast<std::uint64_t>(std::filesystem::file_size(file));
  return read_voxels(in, file, dims, vt, e, value_max, size - pos);
}

} // namespace sortlast
