#pragma once
// What one processor hands its partner at one stage: a small header (sizes and geometry) and the
// data (raw pixels, an RLE stream, or the raw pixels packed and compressed by zlib or LZ4). Only
// the sizes matter on a simulated network; the content is handed over by pointer.
#include "compositing/codecs/rle.hpp"
#include "compositing/footprint.hpp"

#include <cstdint>
#include <vector>

namespace sortlast {

// Fixed part of every header: payload size, pixel count, codec and rectangle mode.
constexpr std::uint64_t kMessageFixedHeaderBytes = 16;

struct Message {
  Footprint footprint;    // where the payload's pixels belong (sender's sent region, clipped)
  std::vector<Pixel> raw; // Codec::None: every footprint pixel, blanks included
  RleStream rle;          // Codec::Rle
  std::vector<std::uint8_t> compressed; // Codec::Zlib, Codec::Lz4: the packed raw pixels,
                                        // compressed as one block (empty for no pixels)
  std::uint64_t header_bytes = 0;
  std::uint64_t payload_bytes = 0;
  std::uint64_t bytes() const { return header_bytes + payload_bytes; }
};

} // namespace sortlast
