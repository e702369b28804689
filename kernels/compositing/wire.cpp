#include "compositing/wire.hpp"

#include "compositing/codecs/codec.hpp"
#include "compositing/codecs/rle.hpp"
#include "compositing/footprint.hpp"

#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace sortlast {

namespace {
struct FixedHeader {
  std::uint64_t payload_bytes;
  std::uint32_t pixels;
  std::uint16_t codec;
  std::uint16_t mode;
};
static_assert(sizeof(FixedHeader) == kMessageFixedHeaderBytes, "the fixed header is 16 bytes");

void put(std::vector<std::uint8_t>& out, std::int32_t v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof v);
  std::memcpy(out.data() + at, &v, sizeof v);
}

std::int32_t get(const std::uint8_t* data, std::size_t& pos) {
  std::int32_t v = 0;
  std::memcpy(&v, data + pos, sizeof v);
  pos += sizeof v;
  return v;
}

std::runtime_error bad(const std::string& what) {
  return std::runtime_error("message header: " + what);
}
} // namespace

std::vector<std::uint8_t> encode_header(const Message& m, const Region& region,
                                        const Method& method) {
  const Footprint& f = m.footprint;
  if (f.pixels > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error(
        fmt::format("message of {} pixels: the header holds 32 bits", f.pixels));
  const FixedHeader h{m.payload_bytes, static_cast<std::uint32_t>(f.pixels),
                      static_cast<std::uint16_t>(method.codec),
                      static_cast<std::uint16_t>(method.rect)};
  std::vector<std::uint8_t> out(sizeof h);
  std::memcpy(out.data(), &h, sizeof h);
  if (method.rect == RectMode::Single) {
    const Rect b = f.segments.empty() ? Rect{} : f.bounds;
    for (const int v : {b.x0, b.y0, b.x1, b.y1})
      put(out, v);
  } else if (method.rect == RectMode::Multiple) {
    put(out, f.first_row_index);
    put(out, f.last_row_index);
    // one segment per row at most, rows in increasing index; rows between without one: (0, 0)
    int j = f.first_row_index;
    for (const RowSegment& s : f.segments) {
      const int row = (s.y - region.y_first) / region.y_step;
      for (; j < row; ++j) {
        put(out, 0);
        put(out, 0);
      }
      put(out, s.x0);
      put(out, s.x1);
      j = row + 1;
    }
  }
  if (out.size() != m.header_bytes)
    throw std::logic_error(
        fmt::format("message header: {} bytes encoded, {} counted", out.size(), m.header_bytes));
  return out;
}

Message decode_header(const std::uint8_t* data, std::size_t size, const Region& region,
                      const Method& method) {
  if (size < sizeof(FixedHeader))
    throw bad(fmt::format("{} bytes, at least {} expected", size, sizeof(FixedHeader)));
  FixedHeader h{};
  std::memcpy(&h, data, sizeof h);
  if (h.codec != static_cast<std::uint16_t>(method.codec) ||
      h.mode != static_cast<std::uint16_t>(method.rect))
    throw bad(fmt::format("codec {} and mode {}, the method's are {} and {}", h.codec, h.mode,
                          static_cast<int>(method.codec), static_cast<int>(method.rect)));
  Message m;
  std::size_t pos = sizeof h;
  const auto expect = [&](std::size_t bytes) {
    if (size != bytes) throw bad(fmt::format("{} bytes, {} expected", size, bytes));
  };
  if (method.rect == RectMode::None) {
    expect(pos);
    m.footprint = make_footprint(region, RectMode::None, Rect{}, RowSpans{});
  } else if (method.rect == RectMode::Single) {
    expect(pos + 4 * sizeof(std::int32_t));
    Rect b;
    b.x0 = get(data, pos);
    b.y0 = get(data, pos);
    b.x1 = get(data, pos);
    b.y1 = get(data, pos);
    // the empty rectangle as encode_header writes it, or one inside the region's bounds: checked
    // before any arithmetic on it (a hostile x1 = 2^31 - 1 must not overflow the row search)
    // (field by field: Rect's == calls any two empty rectangles equal)
    const Rect hull = region.bounds();
    const bool zero = b.x0 == 0 && b.y0 == 0 && b.x1 == 0 && b.y1 == 0;
    if (!zero &&
        (b.empty() || b.x0 < hull.x0 || b.x1 > hull.x1 || b.y0 < hull.y0 || b.y1 > hull.y1))
      throw bad(fmt::format("rectangle [{}, {}) x [{}, {}) is not inside the region's [{}, {}) x "
                            "[{}, {})",
                            b.x0, b.x1, b.y0, b.y1, hull.x0, hull.x1, hull.y0, hull.y1));
    m.footprint = make_footprint(region, RectMode::Single, b, RowSpans{});
    if (!(m.footprint.bounds == b))
      throw bad(fmt::format("rectangle [{}, {}) x [{}, {}) is not a footprint of the region", b.x0,
                            b.x1, b.y0, b.y1));
  } else {
    if (size < pos + 2 * sizeof(std::int32_t))
      throw bad(fmt::format("{} bytes: no row range", size));
    const int first = get(data, pos), last = get(data, pos);
    const bool none = static_cast<std::int64_t>(last) == static_cast<std::int64_t>(first) - 1;
    if (!none && (first < 0 || last < first || last >= region.rows))
      throw bad(
          fmt::format("rows [{}, {}] outside the region's {} rows", first, last, region.rows));
    const std::size_t rows = none ? 0 : static_cast<std::size_t>(last - first + 1);
    expect(pos + rows * 2 * sizeof(std::int32_t));
    RowSpans mbr(region.empty() ? 0 : region.row_y(region.rows - 1) + 1);
    for (std::size_t i = 0; i < rows; ++i) {
      const int x0 = get(data, pos), x1 = get(data, pos);
      if (x1 > x0 && (x0 < region.x0 || x1 > region.x1))
        throw bad(fmt::format("span [{}, {}) outside the region's [{}, {})", x0, x1, region.x0,
                              region.x1));
      if (x1 > x0) mbr[region.row_y(first + static_cast<int>(i))] = Span{x0, x1};
    }
    m.footprint = make_footprint(region, RectMode::Multiple, Rect{}, mbr);
    if (!none && (m.footprint.first_row_index != first || m.footprint.last_row_index != last))
      throw bad(fmt::format("rows [{}, {}] begin or end with an empty span", first, last));
  }
  if (m.footprint.pixels != h.pixels)
    throw bad(
        fmt::format("{} pixels announced, the geometry holds {}", h.pixels, m.footprint.pixels));
  m.header_bytes = size;
  m.payload_bytes = h.payload_bytes;
  if (method.codec == Codec::None && m.payload_bytes != m.footprint.pixels * kPixelBytes)
    throw bad(
        fmt::format("{} payload bytes for {} raw pixels", m.payload_bytes, m.footprint.pixels));
  return m;
}

PayloadView payload_bytes(const Message& m, const Method& method,
                          std::vector<std::uint8_t>& scratch) {
  PayloadView v;
  if (method.codec == Codec::Rle) {
    scratch = rle_serialize(m.rle);
    v = {scratch.data(), scratch.size()};
  } else if (is_byte_codec(method.codec)) {
    v = {m.compressed.data(), m.compressed.size()};
  } else {
    v = {reinterpret_cast<const std::uint8_t*>(m.raw.data()), m.raw.size() * sizeof(Pixel)};
  }
  if (v.size != m.payload_bytes)
    throw std::logic_error(
        fmt::format("message payload: {} bytes to send, {} counted", v.size, m.payload_bytes));
  return v;
}

void decode_payload(const std::uint8_t* data, std::size_t size, const Method& method, Message& m) {
  if (size != m.payload_bytes)
    throw std::runtime_error(
        fmt::format("message payload: {} bytes, its header says {}", size, m.payload_bytes));
  if (method.codec == Codec::Rle) {
    m.rle = rle_parse(data, size);
  } else if (is_byte_codec(method.codec)) {
    m.compressed.assign(data, data + size);
  } else {
    m.raw.resize(size / sizeof(Pixel));
    if (size > 0) std::memcpy(m.raw.data(), data, size);
  }
}

} // namespace sortlast
