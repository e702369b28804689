#pragma once
// What each byte codec's file (codecs/<key>.cpp) defines; codec.cpp dispatches to them by
// Codec (byte_codec_list.def). Contracts as compress_bytes / decompress_bytes in codec.hpp.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace sortlast::codecs {

#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  void compress_##key(const void* data, std::size_t size, std::vector<std::uint8_t>& out,          \
                      int level);                                                                  \
  void decompress_##key(const std::uint8_t* data, std::size_t size, void* out,                     \
                        std::size_t out_size);
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC

} // namespace sortlast::codecs
