#include "scene/io/inflate.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>
#include <zlib.h>

namespace sortlast {

namespace {
// Owns a z_stream so that every exit path releases zlib's state.
struct Inflater {
  z_stream zs{};
  Inflater(const std::string& file) {
    // 15 + 32: a 32 KiB window, zlib or gzip header detected automatically
    if (inflateInit2(&zs, 15 + 32) != Z_OK)
      throw std::runtime_error(fmt::format("{}: cannot initialise zlib", file));
  }
  ~Inflater() { inflateEnd(&zs); }
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;
};
} // namespace

std::vector<unsigned char> inflate_exact(std::istream& in, const std::string& file,
                                         std::uint64_t available, std::uint64_t need,
                                         const std::string& what) {
  // deflate cannot expand a byte into more than 1032 (plus headers): anything beyond that is
  // a header lying about the size, caught before the output is allocated
  if (need / 1032 > available + 1024)
    throw std::runtime_error(fmt::format(
        "{}: {} bytes of compressed data cannot hold the {} bytes that {} need (truncated, or "
        "sizes wrong)",
        file, available, need, what));
  // one byte more than needed: a stream that fills it holds too much
  std::vector<unsigned char> out(static_cast<std::size_t>(need) + 1);
  std::vector<unsigned char> chunk(std::size_t(1) << 20);
  Inflater z(file);
  std::uint64_t left = available, produced = 0;
  bool ended = false;
  for (;;) {
    if (z.zs.avail_in == 0) {
      if (left == 0) break;
      const auto want = static_cast<std::streamsize>(std::min<std::uint64_t>(left, chunk.size()));
      in.read(reinterpret_cast<char*>(chunk.data()), want);
      const auto got = static_cast<std::uint64_t>(in.gcount());
      if (got == 0) break;
      left -= got;
      z.zs.next_in = chunk.data();
      z.zs.avail_in = static_cast<uInt>(got);
    }
    z.zs.next_out = out.data() + produced;
    z.zs.avail_out = static_cast<uInt>(std::min<std::uint64_t>(out.size() - produced, 1u << 30));
    const uInt before = z.zs.avail_out;
    const int ret = inflate(&z.zs, Z_NO_FLUSH);
    produced += before - z.zs.avail_out;
    if (produced > need)
      throw std::runtime_error(fmt::format(
          "{}: compressed data holds more than the {} bytes that {} need", file, need, what));
    if (ret == Z_STREAM_END) {
      ended = true;
      if (produced == need) break;
      // a further gzip member may follow (concatenated streams)
      if (z.zs.avail_in == 0 && left == 0) break;
      inflateReset(&z.zs);
      ended = false;
      continue;
    }
    if (ret == Z_DATA_ERROR || ret == Z_NEED_DICT || ret == Z_STREAM_ERROR)
      throw std::runtime_error(fmt::format("{}: corrupt compressed data ({})", file,
                                           z.zs.msg ? z.zs.msg : "invalid stream"));
    if (ret == Z_MEM_ERROR)
      throw std::runtime_error(fmt::format("{}: out of memory while decompressing", file));
    // Z_OK, or Z_BUF_ERROR (no progress: more input needed), loop to refill
    if (ret == Z_BUF_ERROR && z.zs.avail_in != 0)
      throw std::runtime_error(fmt::format("{}: corrupt compressed data (no progress)", file));
  }
  if (!ended)
    throw std::runtime_error(
        fmt::format("{}: compressed data truncated: it ends after {} of the {} bytes that {} need",
                    file, produced, need, what));
  if (produced != need)
    throw std::runtime_error(
        fmt::format("{}: compressed data holds {} bytes, {} need {}", file, produced, what, need));
  out.pop_back();
  return out;
}

} // namespace sortlast
