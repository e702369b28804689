#include "atomic_file.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace sortlast::app {

namespace {
// Unique among processes and hosts: shards of one sweep on several nodes may share a cache on
// a network file system, where process ids repeat.
std::string temporary_for(const std::string& path) {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  return fmt::format("{}.tmp.{}.{}", path, host, static_cast<long>(::getpid()));
}
} // namespace

void write_atomically_via_path(const std::string& path,
                               const std::function<void(const std::string&)>& write_to) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const std::string tmp = temporary_for(path);
  try {
    write_to(tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  write_atomically_via_path(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", path));
  });
}

} // namespace sortlast::app
