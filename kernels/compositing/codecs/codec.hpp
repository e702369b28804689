#pragma once
// General-purpose byte codecs on a packed pixel buffer. The registry is byte_codec_list.def
// (zlib and LZ4 today, one file each in this folder, through the libraries' one-shot APIs). A
// message of a byte-codec method carries its footprint's pixels packed as they are (16-byte float
// RGBA, blanks included, as Codec::None sends them) and compressed as one block; the receiver
// decompresses into a buffer of the footprint's size and composites it.
#include "compositing/method.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sortlast {

// zlib's level: Z_BEST_SPEED (1). Compositing compresses on the critical path of every round,
// so the fastest deflate is the one a real code would pick; higher levels cost several times
// the CPU for a few per cent of size on float pixels (bench: codec/zlib6 beside codec/zlib1).
constexpr int kZlibLevel = 1;

// True for the byte codecs (byte_codec_list.def), which compress the packed raw buffer.
bool is_byte_codec(Codec c);

// Compresses `size` bytes into `out` (resized to the compressed size). `level` is zlib's (only
// for Codec::Zlib; the bench measures other levels). Throws std::invalid_argument for a codec
// that is not a byte codec or an input the library cannot take, std::runtime_error if the
// library fails.
void compress_bytes(Codec codec, const void* data, std::size_t size, std::vector<std::uint8_t>& out,
                    int level = kZlibLevel);
// Decompresses `size` bytes into exactly `out_size` bytes at `out`. Throws std::runtime_error
// naming the codec if the stream is corrupt or does not decompress to exactly `out_size` bytes.
void decompress_bytes(Codec codec, const std::uint8_t* data, std::size_t size, void* out,
                      std::size_t out_size);

} // namespace sortlast
