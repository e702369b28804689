#pragma once
// Work counters: what each kernel call did, in units the cost model charges time for.
// The simulator turns these into seconds; the kernels never look at a clock.
#include "compositing/method.hpp"

#include <cstdint>
#include <stdexcept>

namespace sortlast {

struct WorkCounters {
  std::uint64_t scanned = 0; // pixels examined for blankness (BR/MBR build, RLE encode)
  std::uint64_t copied = 0;  // pixels copied into a send buffer
  std::uint64_t runs_encoded = 0;
  std::uint64_t composited = 0; // pixels passed through the over operator
  std::uint64_t runs_decoded = 0;
  std::uint64_t rows_updated = 0;   // scanline spans touched by an MBR/BR update
  std::uint64_t bytes_produced = 0; // bytes written into messages (compressed, for byte codecs)
  // byte codecs (codecs/byte_codec_list.def), in uncompressed bytes: key_compressed is the
  // compressor's input on the send side, key_decompressed the decompressor's output on the
  // receive side
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  std::uint64_t key##_compressed = 0;                                                              \
  std::uint64_t key##_decompressed = 0;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC

  // The counter of a byte codec's input (send side) or output (receive side); throws
  // std::invalid_argument for raw and RLE, which have none.
  std::uint64_t& compressed(Codec c) {
    return codec_counter(c, true);
  }
  std::uint64_t& decompressed(Codec c) {
    return codec_counter(c, false);
  }

  WorkCounters& operator+=(const WorkCounters& o) {
    scanned += o.scanned;
    copied += o.copied;
    runs_encoded += o.runs_encoded;
    composited += o.composited;
    runs_decoded += o.runs_decoded;
    rows_updated += o.rows_updated;
    bytes_produced += o.bytes_produced;
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  key##_compressed += o.key##_compressed;                                                          \
  key##_decompressed += o.key##_decompressed;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
    return *this;
  }

private:
  std::uint64_t& codec_counter(Codec c, bool send) {
    switch (c) {
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  case Codec::Enumerator:                                                                          \
    return send ? key##_compressed : key##_decompressed;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
    default:
      throw std::invalid_argument("work counters: not a byte codec");
    }
  }
};

inline bool operator==(const WorkCounters& x, const WorkCounters& y) {
  bool same = x.scanned == y.scanned && x.copied == y.copied && x.runs_encoded == y.runs_encoded &&
              x.composited == y.composited && x.runs_decoded == y.runs_decoded &&
              x.rows_updated == y.rows_updated && x.bytes_produced == y.bytes_produced;
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  same = same && x.key##_compressed == y.key##_compressed &&                                       \
         x.key##_decompressed == y.key##_decompressed;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  return same;
}

} // namespace sortlast
