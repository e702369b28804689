// zlib (deflate) through its one-shot API: compress2 / uncompress.
#include "compositing/codecs/byte_codec.hpp"
#include "compositing/codecs/codec.hpp"

#include <fmt/format.h>
#include <limits>
#include <stdexcept>
#include <zlib.h>

namespace sortlast::codecs {

static_assert(kZlibLevel == Z_BEST_SPEED, "kZlibLevel is documented as Z_BEST_SPEED");

void compress_zlib(const void* data, std::size_t size, std::vector<std::uint8_t>& out, int level) {
  if (size > std::numeric_limits<uLong>::max())
    throw std::invalid_argument(fmt::format("zlib: {} bytes is too large a buffer", size));
  uLongf bound = compressBound(static_cast<uLong>(size));
  out.resize(bound);
  const int rc = compress2(out.data(), &bound, static_cast<const Bytef*>(data),
                           static_cast<uLong>(size), level);
  if (rc != Z_OK) throw std::runtime_error(fmt::format("zlib: compress2 failed ({})", rc));
  out.resize(bound);
}

void decompress_zlib(const std::uint8_t* data, std::size_t size, void* out, std::size_t out_size) {
  uLongf got = static_cast<uLongf>(out_size);
  const int rc = uncompress(static_cast<Bytef*>(out), &got, data, static_cast<uLong>(size));
  if (rc != Z_OK || got != out_size)
    throw std::runtime_error(fmt::format(
        "zlib: a {}-byte stream does not decompress to the footprint's {} bytes ({}, got {})", size,
        out_size,
        rc == Z_OK          ? "ok"
        : rc == Z_BUF_ERROR ? "too long or truncated"
                            : "corrupt",
        got));
}

} // namespace sortlast::codecs
