#include "tools/store/checked_file.hpp"

#include "tools/store/atomic_file.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>
#include <zlib.h>

namespace sortlast::app {

namespace {
constexpr const char* kSizeTag = "body ";
// "body " + 16 hex + " crc32 " + 8 hex: fixed width, so it can be written first and filled in
constexpr std::size_t kLineBytes = 5 + 16 + 7 + 8;

std::string size_line(std::uint64_t size, unsigned long crc) {
  return fmt::format("{}{:016x} crc32 {:08x}", kSizeTag, size, crc);
}

// CRC-32 of `size` bytes from the stream's position, in bounded memory.
unsigned long crc_of_stream(std::istream& in, std::uint64_t size) {
  std::array<char, 1 << 16> buf{};
  uLong crc = ::crc32(0L, Z_NULL, 0);
  while (size > 0) {
    const auto want = static_cast<std::streamsize>(std::min<std::uint64_t>(size, buf.size()));
    in.read(buf.data(), want);
    if (in.gcount() != want) throw std::runtime_error("body shorter than its size");
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(buf.data()), static_cast<uInt>(want));
    size -= static_cast<std::uint64_t>(want);
  }
  return crc;
}
} // namespace

unsigned long crc32_of(const char* data, std::size_t size) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  while (size > 0) { // zlib takes uInt lengths
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    size -= chunk;
  }
  return crc;
}

void write_checked(const std::string& path, const std::string& magic, const std::string& key,
                   const std::function<void(std::ostream&)>& body) {
  write_atomically_via_path(path, [&](const std::string& tmp) {
    std::fstream f(tmp, std::ios::binary | std::ios::in | std::ios::out | std::ios::trunc);
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", path));
    f << magic << '\n' << key << '\n';
    const std::streamoff line_at = f.tellp();
    f << size_line(0, 0) << '\n';
    const std::streamoff body_at = f.tellp();
    body(f);
    f.flush();
    const std::streamoff end = f.tellp();
    if (!f || end < body_at) throw std::runtime_error(fmt::format("{}: write failed", path));
    const auto size = static_cast<std::uint64_t>(end - body_at);
    f.seekg(body_at);
    const unsigned long crc = crc_of_stream(f, size);
    f.seekp(line_at);
    f << size_line(size, crc);
    f.flush();
    if (!f) throw std::runtime_error(fmt::format("{}: write failed", path));
  });
}

CheckedEntry open_checked(const std::string& path, const std::string& magic,
                          const std::string& key) {
  CheckedEntry e;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return e;
  e.body.open(path, std::ios::binary);
  std::string stored_magic, stored_key, line;
  std::getline(e.body, stored_magic);
  std::getline(e.body, stored_key);
  if (!e.body || stored_magic != magic || stored_key != key) {
    e.state = CheckedEntry::State::Stale;
    e.problem = stored_magic != magic
                    ? fmt::format("layout '{}', expected '{}'", stored_magic, magic)
                    : "written for another case";
    return e;
  }
  e.state = CheckedEntry::State::Damaged;
  std::getline(e.body, line);
  unsigned long long size = 0;
  unsigned long crc = 0;
  if (!e.body.good() || line.size() != kLineBytes ||
      std::sscanf(line.c_str(), "body %16llx crc32 %8lx", &size, &crc) != 2) {
    e.problem = "no size and checksum line";
    return e;
  }
  // the size of the file opened (not of the path: another process may rename a new entry there)
  const std::streamoff body_at = e.body.tellg();
  e.body.seekg(0, std::ios::end);
  const std::streamoff end = e.body.tellg();
  e.body.seekg(body_at);
  if (body_at < 0 || end < body_at || static_cast<std::uint64_t>(end - body_at) != size) {
    e.problem = fmt::format("{} body bytes on disk, the entry says {}",
                            end >= body_at ? end - body_at : 0, size);
    return e;
  }
  try {
    if (crc_of_stream(e.body, size) != crc) {
      e.problem = "checksum mismatch";
      return e;
    }
  } catch (const std::runtime_error& err) {
    e.problem = err.what();
    return e;
  }
  e.body.clear();
  e.body.seekg(body_at);
  e.size = size;
  e.state = CheckedEntry::State::Intact;
  return e;
}

} // namespace sortlast::app
