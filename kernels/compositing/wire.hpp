#pragma once
// A Message as bytes on a real network (the MPI backend): the header in exactly
// `header_bytes`, the payload in exactly `payload_bytes`, so a real run sends the very bytes
// the simulator charges. The receiver rebuilds the footprint from the header and the region it
// receives (the schedule tells both sides the same region).
//
// Header, little-endian (x86-64 and aarch64 both are):
//   uint64 payload bytes, uint32 footprint pixels, uint16 codec, uint16 rectangle mode;
//   then the geometry (footprint.hpp's geometry_bytes):
//     none: nothing (the footprint is the whole region);
//     BR:   int32 x0, y0, x1, y1 of the footprint's bounds;
//     MBR:  int32 first and last region row index j, then per row j in that range its span
//           int32 x0, x1 (x1 <= x0: no pixels on that row).
// Payload: raw and the byte codecs' block as they are; RLE in rle_serialize's format.
#include "compositing/message.hpp"
#include "compositing/method.hpp"
#include "compositing/region.hpp"

#include <cstdint>
#include <vector>

namespace sortlast {

// The header of `m`, packed by `method` from `region` (the round's send region); its size is
// m.header_bytes.
std::vector<std::uint8_t> encode_header(const Message& m, const Region& region,
                                        const Method& method);

// Parses a header received for `region`: a Message whose footprint, header_bytes and
// payload_bytes are set and whose content is still empty. Throws std::runtime_error naming what
// is wrong (size, codec or mode other than the method's, geometry outside the region, a pixel
// count that does not match the geometry).
Message decode_header(const std::uint8_t* data, std::size_t size, const Region& region,
                      const Method& method);

// The payload of `m`, m.payload_bytes long. Raw pixels are sent from the message's own memory:
// `bytes` points into `m` (valid while it lives) or into `scratch` (RLE).
struct PayloadView {
  const std::uint8_t* bytes = nullptr;
  std::size_t size = 0;
};
PayloadView payload_bytes(const Message& m, const Method& method,
                          std::vector<std::uint8_t>& scratch);

// Fills the content of `m` (from decode_header) from its received payload. Throws
// std::runtime_error if the size is not m.payload_bytes or the stream does not parse.
void decode_payload(const std::uint8_t* data, std::size_t size, const Method& method, Message& m);

} // namespace sortlast
