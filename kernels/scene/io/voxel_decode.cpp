#include "scene/io/voxel_decode.hpp"

#include "compositing/memory_estimate.hpp"
#include "scene/io/inflate.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::detail {

namespace {
constexpr long long kMaxVoxels = 1LL << 31; // the Volume's limit (4 GiB of uint16)

// Unsigned integer of `n` bytes at p in the given byte order.
std::uint32_t load_uint(const unsigned char* p, int n, Endian e) {
  std::uint32_t v = 0;
  for (int b = 0; b < n; ++b)
    v |= std::uint32_t(p[e == Endian::Little ? b : n - 1 - b]) << (8 * b);
  return v;
}
} // namespace

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::uint64_t bytes_per_voxel(VoxelType type) {
  switch (type) {
  case VoxelType::U8:
    return 1;
  case VoxelType::U16:
  case VoxelType::I16:
    return 2;
  case VoxelType::F32:
    return 4;
  }
  return 1;
}

std::array<int, 3> checked_dims(const std::string& file, const std::string& field,
                                const std::array<long long, 3>& d, VoxelType type) {
  for (long long v : d)
    if (v < 1 || v > kMaxVoxels)
      throw std::runtime_error(fmt::format("{}: {} {} x {} x {}: each extent must be in [1, 2^31]",
                                           file, field, d[0], d[1], d[2]));
  // before the 2^31 limit, so that a request the machine cannot hold says how much it needs:
  // the stored uint16 voxels, the file's bytes and (float32) the decoded floats
  const std::uint64_t input = bytes_per_voxel(type) + (type == VoxelType::F32 ? 4 : 0);
  const std::string refusal = memory_refusal(
      volume_bytes(std::uint64_t(d[0]), std::uint64_t(d[1]), std::uint64_t(d[2]), input));
  if (!refusal.empty())
    throw std::runtime_error(fmt::format("{}: {} {} x {} x {} of {} voxels: reading it {}", file,
                                         field, d[0], d[1], d[2], voxel_type_name(type), refusal));
  // each factor <= 2^31, so the partial product cannot overflow before it is checked
  const long long xy = d[0] * d[1];
  if (xy > kMaxVoxels || xy * d[2] > kMaxVoxels)
    throw std::runtime_error(fmt::format("{}: {} {} x {} x {}: more than 2^31 voxels (too large)",
                                         file, field, d[0], d[1], d[2]));
  return {int(d[0]), int(d[1]), int(d[2])};
}

std::string describe(const std::array<int, 3>& dims, VoxelType type) {
  return fmt::format("{} x {} x {} {} voxels", dims[0], dims[1], dims[2], voxel_type_name(type));
}

std::uint64_t regular_file_size(const std::string& file, const char* what) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status))
    throw std::runtime_error(fmt::format("{}: cannot open {} (no such file)", file, what));
  if (!std::filesystem::is_regular_file(status))
    throw std::runtime_error(
        fmt::format("{}: cannot read {}: not a regular file{}", file, what,
                    std::filesystem::is_directory(status) ? " (a directory)" : ""));
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot read {}: {}", file, what, ec.message()));
  return static_cast<std::uint64_t>(size);
}

std::vector<unsigned char> read_payload(std::istream& in, const std::string& file,
                                        std::uint64_t available, bool compressed,
                                        const std::array<int, 3>& dims, VoxelType type) {
  const std::uint64_t need =
      bytes_per_voxel(type) * std::uint64_t(dims[0]) * std::uint64_t(dims[1]) * dims[2];
  if (compressed) return inflate_exact(in, file, available, need, describe(dims, type));
  if (available != need)
    throw std::runtime_error(fmt::format("{}: holds {} bytes of voxel data, {} need {}", file,
                                         available, describe(dims, type), need));
  std::vector<unsigned char> buf(static_cast<std::size_t>(need));
  if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(need)))
    throw std::runtime_error(fmt::format("{}: could not read {} bytes of voxel data", file, need));
  return buf;
}

Volume decode_voxels(const std::string& file, const std::vector<unsigned char>& bytes,
                     const std::array<int, 3>& dims, VoxelType type, Endian endian, float value_max,
                     const Spacing& spacing) {
  const bool is_unsigned = type == VoxelType::U8 || type == VoxelType::U16;
  if (value_max > 0.0f && !is_unsigned)
    throw std::runtime_error(fmt::format(
        "{}: value_max applies to uint8 and uint16 data only ({} data is stored with its own "
        "map; use a transfer function in value units)",
        file, voxel_type_name(type)));
  if (value_max <= 0.0f) value_max = type == VoxelType::U8 ? 255.0f : 65535.0f;
  Volume v;
  try {
    v = Volume(dims[0], dims[1], dims[2], value_max);
    v.set_spacing(spacing);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", file, e.what()));
  }
  auto& data = v.data();
  const std::size_t n = data.size();
  const unsigned char* p = bytes.data();
  switch (type) {
  case VoxelType::U8:
    std::copy(bytes.begin(), bytes.end(), data.begin());
    break;
  case VoxelType::U16:
    for (std::size_t i = 0; i < n; ++i)
      data[i] = static_cast<std::uint16_t>(load_uint(p + 2 * i, 2, endian));
    break;
  case VoxelType::I16:
    // two's complement raw + 32768 is the raw bit pattern with its sign bit flipped: lossless
    for (std::size_t i = 0; i < n; ++i)
      data[i] = static_cast<std::uint16_t>(load_uint(p + 2 * i, 2, endian) ^ 0x8000u);
    v.set_to_value({1.0, -32768.0});
    break;
  case VoxelType::F32: {
    std::vector<float> f(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t bits = load_uint(p + 4 * i, 4, endian);
      std::memcpy(&f[i], &bits, sizeof bits);
      if (!std::isfinite(f[i]))
        throw std::runtime_error(
            fmt::format("{}: float32 voxel {} is not finite (NaN or infinite)", file, i));
    }
    const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
    const double fmin = *lo, range = double(*hi) - double(*lo);
    // quantise over the data's own range; a constant volume keeps slope 1 (all stored 0)
    const double slope = range > 0.0 ? range / 65535.0 : 1.0;
    for (std::size_t i = 0; i < n; ++i)
      data[i] = static_cast<std::uint16_t>(
          range > 0.0 ? std::lround((double(f[i]) - fmin) / range * 65535.0) : 0);
    v.set_to_value({slope, fmin});
    break;
  }
  }
  return v;
}

float parse_positive(const std::string& file, const std::string& field, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !trim(end).empty() || !std::isfinite(v) || !(v > 0.0))
    throw std::runtime_error(
        fmt::format("{}: {}: '{}' is not a positive number", file, field, text));
  return static_cast<float>(v);
}

} // namespace sortlast::detail
