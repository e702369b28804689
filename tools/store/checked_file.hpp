#pragma once
// Cache entries that know when they are damaged. A crash, a full disk or a stray write can leave
// an entry truncated, extended or with flipped bits that still parse; a size and a CRC-32 (zlib)
// of the body make every such entry detectable, so the caller recomputes it instead of using it.
//
// Layout: "<magic>\n<key>\nbody <size, 16 hex digits> crc32 <8 hex digits>\n<body bytes>".
#include <fstream>
#include <functional>
#include <iosfwd>
#include <string>

namespace sortlast::app {

// Writes magic, key and body(stream) atomically (write_atomically), then fills in the body's size
// and checksum before the rename.
void write_checked(const std::string& path, const std::string& magic, const std::string& key,
                   const std::function<void(std::ostream&)>& body);

struct CheckedEntry {
  enum class State { Missing, Stale, Damaged, Intact };
  State state = State::Missing;
  std::string problem;  // what is wrong, for Stale and Damaged
  std::ifstream body;   // positioned at the first body byte when Intact
  std::size_t size = 0; // body bytes
};

// Stale: another magic (another layout version) or another key (a hash collision); Damaged: the
// size or the checksum disagrees with the bytes on disk.
CheckedEntry open_checked(const std::string& path, const std::string& magic,
                          const std::string& key);

// CRC-32 of a byte range (zlib's), for entries that carry their checksum inside (traces).
unsigned long crc32_of(const char* data, std::size_t size);

} // namespace sortlast::app
