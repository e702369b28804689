#pragma once
// Work counters: what each kernel call did, in units the cost model charges time for.
// The simulator turns these into seconds; the kernels never look at a clock.
#include <cstdint>

namespace sortlast {

struct WorkCounters {
  std::uint64_t scanned = 0; // pixels examined for blankness (BR/MBR build, RLE encode)
  std::uint64_t copied = 0;  // pixels copied into a send buffer
  std::uint64_t runs_encoded = 0;
  std::uint64_t composited = 0; // pixels passed through the over operator
  std::uint64_t runs_decoded = 0;
  std::uint64_t rows_updated = 0;   // scanline spans touched by an MBR/BR update
  std::uint64_t bytes_produced = 0; // bytes written into messages (compressed, for zlib/LZ4)
  // byte codecs (codec.hpp), in uncompressed bytes: the compressor's input on the send side,
  // the decompressor's output on the receive side
  std::uint64_t zlib_compressed = 0;
  std::uint64_t zlib_decompressed = 0;
  std::uint64_t lz4_compressed = 0;
  std::uint64_t lz4_decompressed = 0;

  WorkCounters& operator+=(const WorkCounters& o) {
    scanned += o.scanned;
    copied += o.copied;
    runs_encoded += o.runs_encoded;
    composited += o.composited;
    runs_decoded += o.runs_decoded;
    rows_updated += o.rows_updated;
    bytes_produced += o.bytes_produced;
    zlib_compressed += o.zlib_compressed;
    zlib_decompressed += o.zlib_decompressed;
    lz4_compressed += o.lz4_compressed;
    lz4_decompressed += o.lz4_decompressed;
    return *this;
  }
};

inline bool operator==(const WorkCounters& x, const WorkCounters& y) {
  return x.scanned == y.scanned && x.copied == y.copied && x.runs_encoded == y.runs_encoded &&
         x.composited == y.composited && x.runs_decoded == y.runs_decoded &&
         x.rows_updated == y.rows_updated && x.bytes_produced == y.bytes_produced &&
         x.zlib_compressed == y.zlib_compressed && x.zlib_decompressed == y.zlib_decompressed &&
         x.lz4_compressed == y.lz4_compressed && x.lz4_decompressed == y.lz4_decompressed;
}

} // namespace sortlast
