// NRRD reader (http://teem.sourceforge.net/nrrd/format.html), the subset CT volumes use:
// 3 dimensions, types uint8/uint16/int16/float32, encodings raw and gzip, attached data or a
// single detached `data file`, spacing from `spacings` or `space directions` (the length of
// each axis vector: an oblique grid is rendered as if axis-aligned).
#include "scene/io/volume_io.hpp"
#include "scene/io/voxel_decode.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sortlast {

namespace {
using detail::trim;

VoxelType nrrd_type(const std::string& file, const std::string& t) {
  if (t == "uchar" || t == "unsigned char" || t == "uint8" || t == "uint8_t") return VoxelType::U8;
  if (t == "ushort" || t == "unsigned short" || t == "uint16" || t == "uint16_t" ||
      t == "unsigned short int")
    return VoxelType::U16;
  if (t == "short" || t == "short int" || t == "signed short" || t == "signed short int" ||
      t == "int16" || t == "int16_t")
    return VoxelType::I16;
  if (t == "float") return VoxelType::F32;
  throw std::runtime_error(
      fmt::format("{}: type '{}' not supported (expected uint8, uint16, int16 or float)", file, t));
}

std::array<long long, 3> parse_sizes(const std::string& file, const std::string& value) {
  std::istringstream ss(value);
  std::array<long long, 3> d{0, 0, 0};
  std::string extra;
  for (long long& v : d)
    if (!(ss >> v))
      throw std::runtime_error(
          fmt::format("{}: sizes '{}': expected 3 positive integers", file, value));
  if (ss >> extra)
    throw std::runtime_error(
        fmt::format("{}: sizes '{}': expected 3 positive integers", file, value));
  return d;
}

Spacing parse_spacings(const std::string& file, const std::string& value) {
  std::istringstream ss(value);
  Spacing s{};
  std::string tok;
  for (float& v : s) {
    if (!(ss >> tok))
      throw std::runtime_error(
          fmt::format("{}: spacings '{}': expected 3 positive numbers", file, value));
    v = detail::parse_positive(file, "spacings", tok);
  }
  if (ss >> tok)
    throw std::runtime_error(
        fmt::format("{}: spacings '{}': expected 3 positive numbers", file, value));
  return s;
}

// "(a,b,c) (d,e,f) (g,h,i)": the spacing along each axis is the length of its vector.
Spacing parse_space_directions(const std::string& file, const std::string& value) {
  Spacing s{};
  std::size_t pos = 0;
  for (float& out : s) {
    const auto open = value.find('(', pos), close = value.find(')', open);
    if (open == std::string::npos || close == std::string::npos)
      throw std::runtime_error(
          fmt::format("{}: space directions '{}': expected 3 vectors (x,y,z)", file, value));
    std::string inner = value.substr(open + 1, close - open - 1);
    std::replace(inner.begin(), inner.end(), ',', ' ');
    std::istringstream ss(inner);
    double len2 = 0, c;
    int count = 0;
    while (ss >> c) {
      len2 += c * c;
      ++count;
    }
    if (count != 3 || !std::isfinite(len2) || !(len2 > 0))
      throw std::runtime_error(fmt::format(
          "{}: space directions '{}': expected 3 non-zero vectors (x,y,z)", file, value));
    out = static_cast<float>(std::sqrt(len2));
    pos = close + 1;
  }
  return s;
}
} // namespace

Volume load_nrrd(const std::string& file, float value_max) {
  const std::uint64_t file_size = detail::regular_file_size(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open volume file", file));
  std::string line;
  if (!std::getline(in, line) || line.rfind("NRRD000", 0) != 0)
    throw std::runtime_error(fmt::format("{}: not a NRRD file (no NRRD000x magic line)", file));
  std::string type, encoding = "raw", endian = "little", data_file;
  std::string sizes;
  bool blank_line = false;
  Spacing spacing{1.0f, 1.0f, 1.0f};
  bool have_directions = false;
  int dimension = 0;
  while (std::getline(in, line)) {
    if (trim(line).empty()) {
      blank_line = true;
      break; // end of header: attached data follows
    }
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
    else if (key == "sizes")
      sizes = value;
    else if (key == "encoding")
      encoding = value;
    else if (key == "endian")
      endian = value;
    else if (key == "data file" || key == "datafile")
      data_file = value;
    else if (key == "spacings" && !have_directions)
      spacing = parse_spacings(file, value);
    else if (key == "space directions") {
      spacing = parse_space_directions(file, value);
      have_directions = true;
    } else if ((key == "line skip" || key == "lineskip" || key == "byte skip" ||
                key == "byteskip") &&
               value != "0")
      throw std::runtime_error(
          fmt::format("{}: '{}: {}' not supported (only 0)", file, key, value));
  }
  if (dimension != 3)
    throw std::runtime_error(fmt::format("{}: dimension is {}, expected 3", file, dimension));
  if (sizes.empty()) throw std::runtime_error(fmt::format("{}: no 'sizes' field", file));
  const VoxelType vt = nrrd_type(file, type);
  const auto dims = detail::checked_dims(file, "sizes", parse_sizes(file, sizes), vt);
  bool gzip = false;
  if (encoding == "gzip" || encoding == "gz")
    gzip = true;
  else if (encoding != "raw")
    throw std::runtime_error(
        fmt::format("{}: encoding '{}' not supported (expected raw or gzip)", file, encoding));
  if (endian != "big" && endian != "little")
    throw std::runtime_error(fmt::format("{}: endian '{}': expected little or big", file, endian));
  const Endian e = endian == "big" ? Endian::Big : Endian::Little;
  if (!data_file.empty()) {
    if (data_file == "LIST" || data_file.find('%') != std::string::npos)
      throw std::runtime_error(
          fmt::format("{}: data file '{}': only a single data file is supported", file, data_file));
    const auto path = (std::filesystem::path(file).parent_path() / data_file).string();
    const std::uint64_t size = detail::regular_file_size(path, "NRRD data file");
    std::ifstream data(path, std::ios::binary);
    if (!data) throw std::runtime_error(fmt::format("{}: cannot open NRRD data file", path));
    const auto bytes = detail::read_payload(data, path, size, gzip, dims, vt);
    return detail::decode_voxels(path, bytes, dims, vt, e, value_max, spacing);
  }
  if (!blank_line)
    throw std::runtime_error(fmt::format(
        "{}: header ends without a blank line and names no 'data file': no voxel data", file));
  const auto pos = static_cast<std::uint64_t>(in.tellg());
  const auto bytes = detail::read_payload(in, file, file_size - pos, gzip, dims, vt);
  return detail::decode_voxels(file, bytes, dims, vt, e, value_max, spacing);
}

} // namespace sortlast
