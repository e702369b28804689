#include "compositing/codecs/codec.hpp"

#include "compositing/codecs/byte_codec.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

bool is_byte_codec(Codec c) {
  switch (c) {
#define SORTLAST_BYTE_CODEC(Enumerator, name, key) case Codec::Enumerator:
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
    return true;
  default:
    return false;
  }
}

void compress_bytes(Codec codec, const void* data, std::size_t size, std::vector<std::uint8_t>& out,
                    int level) {
  switch (codec) {
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  case Codec::Enumerator:                                                                          \
    return codecs::compress_##key(data, size, out, level);
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  default:
    throw std::invalid_argument(
        fmt::format("compress_bytes: codec {} is not a byte codec", to_string(codec)));
  }
}

void decompress_bytes(Codec codec, const std::uint8_t* data, std::size_t size, void* out,
                      std::size_t out_size) {
  switch (codec) {
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  case Codec::Enumerator:                                                                          \
    return codecs::decompress_##key(data, size, out, out_size);
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  default:
    throw std::invalid_argument(
        fmt::format("decompress_bytes: codec {} is not a byte codec", to_string(codec)));
  }
}

} // namespace sortlast
