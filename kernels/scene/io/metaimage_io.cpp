// MetaImage reader (ITK's .mha/.mhd: https://itk.org/Wiki/ITK/MetaIO/Documentation), the subset
// CT volumes use: NDims 3, one channel, ElementType MET_UCHAR/MET_USHORT/MET_SHORT/MET_FLOAT,
// DimSize, ElementSpacing (else ElementSize), BinaryDataByteOrderMSB (or ElementByteOrderMSB),
// CompressedData (a zlib stream), HeaderSize for uncompressed data files, and ElementDataFile
// LOCAL (data follows the header, .mha) or one file name (relative to the header, .mhd). Keys
// are matched case-insensitively; others (Offset, TransformMatrix, ...) are ignored.
#include "scene/io/volume_io.hpp"
#include "scene/io/voxel_decode.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace sortlast {

namespace {
using detail::trim;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool parse_bool(const std::string& file, const std::string& key, const std::string& v) {
  const std::string l = lower(v);
  if (l == "true" || l == "1") return true;
  if (l == "false" || l == "0") return false;
  throw std::runtime_error(fmt::format("{}: {} = '{}': expected True or False", file, key, v));
}

VoxelType met_type(const std::string& file, const std::string& t) {
  if (t == "MET_UCHAR") return VoxelType::U8;
  if (t == "MET_USHORT") return VoxelType::U16;
  if (t == "MET_SHORT") return VoxelType::I16;
  if (t == "MET_FLOAT") return VoxelType::F32;
  throw std::runtime_error(fmt::format(
      "{}: ElementType '{}' not supported (expected MET_UCHAR, MET_USHORT, MET_SHORT or "
      "MET_FLOAT)",
      file, t));
}

long long parse_int(const std::string& file, const std::string& key, const std::string& v) {
  std::istringstream ss(v);
  long long x;
  std::string extra;
  if (!(ss >> x) || (ss >> extra))
    throw std::runtime_error(fmt::format("{}: {} = '{}': expected an integer", file, key, v));
  return x;
}
} // namespace

namespace {
// The header's fields up to ElementDataFile (lower-case keys), and that field's value.
struct MetaHeader {
  std::map<std::string, std::string> fields;
  std::string data_file;
  std::string get(const std::string& key) const {
    const auto it = fields.find(key);
    return it == fields.end() ? std::string() : it->second;
  }
};

MetaHeader read_meta_header(std::istream& in, const std::string& file) {
  MetaHeader h;
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    if (++lines > 1000)
      throw std::runtime_error(fmt::format("{}: no ElementDataFile in the first 1000 lines", file));
    if (trim(line).empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      throw std::runtime_error(fmt::format(
          "{}: line {}: expected 'Key = Value' (not a MetaImage header?)", file, lines));
    const std::string key = lower(trim(line.substr(0, eq)));
    const std::string value = trim(line.substr(eq + 1));
    if (key == "elementdatafile") {
      h.data_file = value;
      break; // the last header field: LOCAL data starts on the next byte
    }
    h.fields[key] = value;
  }
  if (h.data_file.empty())
    throw std::runtime_error(fmt::format("{}: no ElementDataFile (not a MetaImage header?)", file));
  return h;
}

// What the header says of the image: one channel of a 3-D grid, binary, of a known type.
VoxelType check_image_fields(const MetaHeader& h, const std::string& file) {
  if (!h.get("objecttype").empty() && lower(h.get("objecttype")) != "image")
    throw std::runtime_error(
        fmt::format("{}: ObjectType '{}': expected Image", file, h.get("objecttype")));
  if (h.get("ndims") != "3")
    throw std::runtime_error(fmt::format("{}: NDims is '{}', expected 3", file, h.get("ndims")));
  if (!h.get("elementnumberofchannels").empty() && h.get("elementnumberofchannels") != "1")
    throw std::runtime_error(fmt::format("{}: ElementNumberOfChannels {}: expected 1", file,
                                         h.get("elementnumberofchannels")));
  if (!h.get("binarydata").empty() && !parse_bool(file, "BinaryData", h.get("binarydata")))
    throw std::runtime_error(fmt::format("{}: BinaryData = False (ASCII) not supported", file));
  if (h.get("elementtype").empty())
    throw std::runtime_error(fmt::format("{}: no ElementType", file));
  return met_type(file, h.get("elementtype"));
}

std::array<long long, 3> meta_sizes(const MetaHeader& h, const std::string& file) {
  std::array<long long, 3> sizes{};
  std::istringstream ss(h.get("dimsize"));
  std::string extra;
  for (long long& v : sizes)
    if (!(ss >> v))
      throw std::runtime_error(
          fmt::format("{}: DimSize '{}': expected 3 positive integers", file, h.get("dimsize")));
  if (ss >> extra)
    throw std::runtime_error(
        fmt::format("{}: DimSize '{}': expected 3 positive integers", file, h.get("dimsize")));
  return sizes;
}

Spacing meta_spacing(const MetaHeader& h, const std::string& file) {
  Spacing spacing{1.0f, 1.0f, 1.0f};
  const std::string sp_key = !h.get("elementspacing").empty() ? "elementspacing" : "elementsize";
  if (!h.get(sp_key).empty()) {
    const std::string name = sp_key == "elementspacing" ? "ElementSpacing" : "ElementSize";
    std::istringstream ss(h.get(sp_key));
    std::string tok;
    for (float& s : spacing) {
      if (!(ss >> tok))
        throw std::runtime_error(
            fmt::format("{}: {} '{}': expected 3 positive numbers", file, name, h.get(sp_key)));
      s = detail::parse_positive(file, name, tok);
    }
  }
  return spacing;
}

// Where a separate data file's voxels start, by its HeaderSize (-1: at its end); nullopt where
// no HeaderSize applies (LOCAL data starts after the header, a data file at its first byte).
std::optional<std::uint64_t> header_size(const MetaHeader& h, const std::string& file, bool local,
                                         bool compressed, std::uint64_t size, std::uint64_t need) {
  if (h.get("headersize").empty() || local) return std::nullopt;
  const long long hs = parse_int(file, "HeaderSize", h.get("headersize"));
  if (hs == -1 && !compressed) return size >= need ? size - need : 0; // data at the end
  if (hs >= 0 && std::uint64_t(hs) <= size) return std::uint64_t(hs);
  throw std::runtime_error(fmt::format("{}: HeaderSize {}: expected 0..{} or -1", file, hs, size));
}
} // namespace

Volume load_metaimage(const std::string& file, float value_max) {
  const std::uint64_t file_size = detail::regular_file_size(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open volume file", file));
  const MetaHeader h = read_meta_header(in, file);
  const VoxelType vt = check_image_fields(h, file);
  const auto dims = detail::checked_dims(file, "DimSize", meta_sizes(h, file), vt);
  const Spacing spacing = meta_spacing(h, file);
  Endian endian = Endian::Little;
  for (const char* key : {"binarydatabyteordermsb", "elementbyteordermsb"})
    if (!h.get(key).empty() && parse_bool(file, key, h.get(key))) endian = Endian::Big;
  const bool compressed = !h.get("compresseddata").empty() &&
                          parse_bool(file, "CompressedData", h.get("compresseddata"));

  const std::string& data_file = h.data_file;
  if (lower(data_file) == "list" || data_file.find('%') != std::string::npos)
    throw std::runtime_error(fmt::format(
        "{}: ElementDataFile '{}': only LOCAL or a single file is supported", file, data_file));
  const bool local = lower(data_file) == "local";
  const std::string path =
      local ? file : (std::filesystem::path(file).parent_path() / data_file).string();
  const std::uint64_t size = local ? file_size : detail::regular_file_size(path, "data file");
  std::ifstream ext;
  std::istream* data = &in;
  if (!local) {
    ext.open(path, std::ios::binary);
    if (!ext) throw std::runtime_error(fmt::format("{}: cannot open MetaImage data file", path));
    data = &ext;
  }
  const std::uint64_t need =
      detail::bytes_per_voxel(vt) * std::uint64_t(dims[0]) * std::uint64_t(dims[1]) * dims[2];
  std::uint64_t start = local ? static_cast<std::uint64_t>(in.tellg()) : 0;
  if (const auto skip = header_size(h, file, local, compressed, size, need)) {
    start = *skip;
    data->seekg(static_cast<std::streamoff>(start));
  }
  std::uint64_t available = size - start;
  if (compressed && !h.get("compresseddatasize").empty()) {
    const long long cs = parse_int(file, "CompressedDataSize", h.get("compresseddatasize"));
    if (cs < 0 || std::uint64_t(cs) > available)
      throw std::runtime_error(
          fmt::format("{}: CompressedDataSize {} but only {} bytes follow the header (truncated)",
                      path, cs, available));
    available = std::uint64_t(cs);
  }
  const auto bytes = detail::read_payload(*data, path, available, compressed, dims, vt);
  return detail::decode_voxels(path, bytes, dims, vt, endian, value_max, spacing);
}

} // namespace sortlast
