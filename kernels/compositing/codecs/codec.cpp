#include "compositing/codecs/codec.hpp"

#include <fmt/format.h>
#include <limits>
#include <lz4.h>
#include <stdexcept>
#include <zlib.h>

namespace sortlast {

static_assert(kZlibLevel == Z_BEST_SPEED, "kZlibLevel is documented as Z_BEST_SPEED");

bool is_byte_codec(Codec c) {
  return c == Codec::Zlib || c == Codec::Lz4;
}

void compress_bytes(Codec codec, const void* data, std::size_t size, std::vector<std::uint8_t>& out,
                    int level) {
  if (codec == Codec::Zlib) {
    if (size > std::numeric_limits<uLong>::max())
      throw std::invalid_argument(fmt::format("zlib: {} bytes is too large a buffer", size));
    uLongf bound = compressBound(static_cast<uLong>(size));
    out.resize(bound);
    const int rc = compress2(out.data(), &bound, static_cast<const Bytef*>(data),
                             static_cast<uLong>(size), level);
    if (rc != Z_OK) throw std::runtime_error(fmt::format("zlib: compress2 failed ({})", rc));
    out.resize(bound);
  } else if (codec == Codec::Lz4) {
    if (size > static_cast<std::size_t>(LZ4_MAX_INPUT_SIZE))
      throw std::invalid_argument(
          fmt::format("LZ4: {} bytes exceeds LZ4_MAX_INPUT_SIZE ({})", size, LZ4_MAX_INPUT_SIZE));
    const int bound = LZ4_compressBound(static_cast<int>(size));
    out.resize(static_cast<std::size_t>(bound));
    const int n =
        LZ4_compress_default(static_cast<const char*>(data), reinterpret_cast<char*>(out.data()),
                             static_cast<int>(size), bound);
    if (n <= 0 && size > 0) throw std::runtime_error("LZ4: LZ4_compress_default failed");
    out.resize(static_cast<std::size_t>(n));
  } else {
    throw std::invalid_argument(
        fmt::format("compress_bytes: codec {} is not a byte codec", to_string(codec)));
  }
}

void decompress_bytes(Codec codec, const std::uint8_t* data, std::size_t size, void* out,
                      std::size_t out_size) {
  if (codec == Codec::Zlib) {
    uLongf got = static_cast<uLongf>(out_size);
    const int rc = uncompress(static_cast<Bytef*>(out), &got, data, static_cast<uLong>(size));
    if (rc != Z_OK || got != out_size)
      throw std::runtime_error(fmt::format(
          "zlib: a {}-byte stream does not decompress to the footprint's {} bytes ({}, got {})",
          size, out_size,
          rc == Z_OK          ? "ok"
          : rc == Z_BUF_ERROR ? "too long or truncated"
                              : "corrupt",
          got));
  } else if (codec == Codec::Lz4) {
    if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        out_size > static_cast<std::size_t>(LZ4_MAX_INPUT_SIZE))
      throw std::runtime_error(
          fmt::format("LZ4: {} -> {} bytes is too large a block", size, out_size));
    const int n = LZ4_decompress_safe(reinterpret_cast<const char*>(data), static_cast<char*>(out),
                                      static_cast<int>(size), static_cast<int>(out_size));
    if (n < 0 || static_cast<std::size_t>(n) != out_size)
      throw std::runtime_error(
          fmt::format("LZ4: a {}-byte stream does not decompress to the footprint's {} bytes ({})",
                      size, out_size, n < 0 ? "corrupt" : fmt::format("got {}", n)));
  } else {
    throw std::invalid_argument(
        fmt::format("decompress_bytes: codec {} is not a byte codec", to_string(codec)));
  }
}

} // namespace sortlast
