#include "compositing/memory_estimate.hpp"

#include "compositing/pixel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <unistd.h>

namespace sortlast {

namespace {
constexpr const char* kLimitVariable = "SORTLAST_MEMORY_LIMIT";
constexpr std::uint64_t kVoxelBytes = 2; // a Volume stores uint16 (volume.hpp)

// A container's limit (cgroup v2 memory.max, or v1's limit_in_bytes) where it is below the
// machine's memory: past it the process is killed, not refused.
std::uint64_t cgroup_limit() {
  for (const char* file :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(file);
    unsigned long long v = 0;
    if (in >> v) return v; // "max" (no limit) does not parse
  }
  return std::numeric_limits<std::uint64_t>::max();
}

std::uint64_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return cgroup_limit(); // unknown
  return std::min(cgroup_limit(), checked_product({std::uint64_t(pages), std::uint64_t(page)})
                                      .value_or(std::numeric_limits<std::uint64_t>::max()));
}

std::uint64_t parse_limit(const std::string& text) {
  std::size_t used = 0;
  unsigned long long value = 0;
  try {
    if (text.empty() || text[0] == '-') throw std::invalid_argument(text);
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string suffix = used ? text.substr(used) : std::string();
  int shift = -1;
  if (suffix.empty() || suffix == "B") shift = 0;
  if (suffix == "K" || suffix == "KiB") shift = 10;
  if (suffix == "M" || suffix == "MiB") shift = 20;
  if (suffix == "G" || suffix == "GiB") shift = 30;
  if (suffix == "T" || suffix == "TiB") shift = 40;
  const auto bytes = checked_product({value, std::uint64_t(1) << (shift < 0 ? 0 : shift)});
  if (!used || shift < 0 || !bytes || *bytes == 0)
    throw std::invalid_argument(
        fmt::format("{}='{}': expected a positive number of bytes, optionally with K, M, G or T",
                    kLimitVariable, text));
  return *bytes;
}
} // namespace

std::optional<std::uint64_t> checked_product(std::initializer_list<std::uint64_t> factors) {
  std::uint64_t p = 1;
  for (std::uint64_t f : factors) {
    if (f != 0 && p > std::numeric_limits<std::uint64_t>::max() / f) return std::nullopt;
    p *= f;
  }
  return p;
}

std::uint64_t memory_limit_bytes() {
  if (const char* v = std::getenv(kLimitVariable)) return parse_limit(v);
  return physical_memory();
}

std::string memory_limit_description() {
  const std::string size = format_bytes(memory_limit_bytes());
  return std::getenv(kLimitVariable) ? fmt::format("{}'s {}", kLimitVariable, size)
                                     : fmt::format("this machine's {}", size);
}

std::string format_bytes(std::uint64_t bytes) {
  static const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return fmt::format("{} B", bytes);
  double v = double(bytes) / 1024.0;
  int u = 0;
  while (v >= 1024.0 && u < 5) {
    v /= 1024.0;
    ++u;
  }
  return fmt::format("{:.1f} {}", v, units[u]);
}

std::optional<std::uint64_t> volume_bytes(std::uint64_t nx, std::uint64_t ny, std::uint64_t nz,
                                          std::uint64_t input_bytes_per_voxel) {
  const auto voxels = checked_product({nx, ny, nz});
  if (!voxels) return std::nullopt;
  return checked_product({*voxels, kVoxelBytes + input_bytes_per_voxel});
}

std::optional<std::uint64_t> frame_bytes(std::uint64_t width, std::uint64_t height,
                                         std::uint64_t n) {
  const auto screen = checked_product({width, height, std::uint64_t(kPixelBytes)});
  if (!screen) return std::nullopt;
  // subimages and compositor buffers: 2 x n^1/3 screens (rounded up), final and reference: 2
  const auto screens = std::uint64_t(std::ceil(2.0 * std::cbrt(double(n)))) + 2;
  return checked_product({*screen, screens});
}

std::string memory_refusal(std::optional<std::uint64_t> bytes, const std::string& of) {
  if (!bytes)
    return fmt::format("needs more than 2^64 bytes{}, more than {}", of,
                       memory_limit_description());
  if (*bytes <= memory_limit_bytes()) return {};
  return fmt::format("needs about {}{}, more than {}", format_bytes(*bytes), of,
                     memory_limit_description());
}

} // namespace sortlast
