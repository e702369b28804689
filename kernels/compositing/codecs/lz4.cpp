// LZ4 in its default fast mode, through its one-shot API: LZ4_compress_default /
// LZ4_decompress_safe. (`level` is zlib's: LZ4's default mode has none.)
#include "compositing/codecs/byte_codec.hpp"

#include <fmt/format.h>
#include <limits>
#include <lz4.h>
#include <stdexcept>

namespace sortlast::codecs {

void compress_lz4(const void* data, std::size_t size, std::vector<std::uint8_t>& out,
                  int /*level*/) {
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
}

void decompress_lz4(const std::uint8_t* data, std::size_t size, void* out, std::size_t out_size) {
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
}

} // namespace sortlast::codecs
