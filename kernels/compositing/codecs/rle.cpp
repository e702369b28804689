#include "compositing/codecs/rle.hpp"

#include <cstring>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

std::uint64_t rle_worst_case_bytes(std::uint64_t pixels) {
  return pixels == 0 ? 0 : kRunHeaderBytes + static_cast<std::uint64_t>(kPixelBytes) * pixels;
}

std::uint64_t rle_alternating_bytes(std::uint64_t pixels) {
  const std::uint64_t nonblank = (pixels + 1) / 2;
  const std::uint64_t runs = nonblank + (pixels % 2 == 0 && pixels > 0 ? 1 : 0);
  return kRunHeaderBytes * runs + static_cast<std::uint64_t>(kPixelBytes) * nonblank;
}

RleStream rle_encode(const Image& image, const Footprint& footprint, WorkCounters& counters,
                     const std::vector<std::uint8_t>* written_rows) {
  RleStream out;
  // At most every pixel of the footprint is kept: reserving that once replaces the doubling
  // growth's copies and re-faulted pages (a fresh stream ran at 6 % of triad on DRAM-sized
  // images, docs/performance.md); pages never written are never made resident.
  out.pixels.reserve(static_cast<std::size_t>(footprint.pixels));
  rle_encode(image, footprint, out, counters, written_rows);
  return out;
}

void rle_encode(const Image& image, const Footprint& footprint, RleStream& out,
                WorkCounters& counters, const std::vector<std::uint8_t>* written_rows) {
  out.runs.clear();
  out.pixels.clear();
  RunHeader run;
  // Stretch by stretch, not pixel by pixel: find where the blank (then the non-blank) stretch
  // ends, and copy a non-blank stretch with one insert. The pixel-by-pixel loop it replaces
  // ran a mostly blank DRAM-sized image at 49 % of triad (docs/performance.md); same stream.
  for (const RowSegment& seg : footprint.segments) {
    if (written_rows && (*written_rows)[static_cast<std::size_t>(seg.y)] == 0) {
      if (run.nonblank > 0) { // a row never written is one blank stretch, not read
        out.runs.push_back(run);
        run = RunHeader{};
      }
      run.blank += static_cast<std::uint32_t>(seg.x1 - seg.x0);
      continue;
    }
    const Pixel* row = image.row(seg.y);
    int x = seg.x0;
    while (x < seg.x1) {
      int end = x;
      while (end < seg.x1 && is_blank(row[end]))
        ++end;
      if (end > x) {
        if (run.nonblank > 0) {
          out.runs.push_back(run);
          run = RunHeader{};
        }
        run.blank += static_cast<std::uint32_t>(end - x);
        x = end;
      }
      while (end < seg.x1 && !is_blank(row[end]))
        ++end;
      if (end > x) {
        run.nonblank += static_cast<std::uint32_t>(end - x);
        out.pixels.insert(out.pixels.end(), row + x, row + end);
        x = end;
      }
    }
  }
  if (run.blank > 0 || run.nonblank > 0) out.runs.push_back(run);
  counters.scanned += footprint.pixels;
  counters.copied += out.pixels.size();
  counters.runs_encoded += out.runs.size();
  counters.bytes_produced += out.bytes();
}

void rle_validate(const RleStream& stream, const Footprint& footprint) {
  std::uint64_t covered = 0, nonblank = 0;
  for (std::size_t i = 0; i < stream.runs.size(); ++i) {
    const RunHeader& h = stream.runs[i];
    if (h.blank == 0 && h.nonblank == 0)
      throw std::runtime_error(
          fmt::format("RLE stream: run {} is empty (0 blank, 0 non-blank)", i));
    covered += std::uint64_t{h.blank} + h.nonblank;
    nonblank += h.nonblank;
    if (covered > footprint.pixels)
      throw std::runtime_error(
          fmt::format("RLE stream: run {} reaches pixel {}, past the footprint's {} pixels", i,
                      covered, footprint.pixels));
  }
  if (covered != footprint.pixels)
    throw std::runtime_error(fmt::format("RLE stream: runs cover {} pixels, the footprint has {}",
                                         covered, footprint.pixels));
  if (nonblank != stream.pixels.size())
    throw std::runtime_error(
        fmt::format("RLE stream: headers announce {} non-blank pixels, {} present", nonblank,
                    stream.pixels.size()));
}

namespace {
// Walks a footprint pixel by pixel without expanding it.
class FootprintCursor {
public:
  explicit FootprintCursor(const Footprint& f) : f_(f) {}
  void skip(std::uint64_t n) {
    while (n > 0) {
      const std::uint64_t left = remaining_in_segment();
      const std::uint64_t step = std::min(n, left);
      advance(step);
      n -= step;
    }
  }
  // Calls fn(y, x, count) for consecutive pieces, each within one row segment.
  template <class Fn> void take(std::uint64_t n, Fn&& fn) {
    while (n > 0) {
      const std::uint64_t step = std::min(n, remaining_in_segment());
      const RowSegment& s = f_.segments[seg_];
      fn(s.y, s.x0 + offset_, static_cast<std::size_t>(step));
      advance(step);
      n -= step;
    }
  }

private:
  std::uint64_t remaining_in_segment() const {
    return static_cast<std::uint64_t>(f_.segments[seg_].width() - offset_);
  }
  void advance(std::uint64_t step) {
    offset_ += static_cast<int>(step);
    if (offset_ == f_.segments[seg_].width()) {
      ++seg_;
      offset_ = 0;
    }
  }
  const Footprint& f_;
  std::size_t seg_ = 0;
  int offset_ = 0;
};
} // namespace

void rle_decode_composite(const RleStream& stream, const Footprint& footprint, Image& local,
                          Depth received_depth, WorkCounters& counters) {
  rle_validate(stream, footprint);
  FootprintCursor cursor(footprint);
  const Pixel* next = stream.pixels.data();
  for (const RunHeader& h : stream.runs) {
    cursor.skip(h.blank);
    cursor.take(h.nonblank, [&](int y, int x, std::size_t count) {
      composite_span(local.row(y) + x, next, count, received_depth);
      next += count;
    });
  }
  counters.composited += stream.pixels.size();
  counters.runs_decoded += stream.runs.size();
}

std::vector<std::uint8_t> rle_serialize(const RleStream& stream) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(stream.bytes()));
  std::uint8_t* p = out.data();
  const Pixel* px = stream.pixels.data();
  for (const RunHeader& h : stream.runs) {
    std::memcpy(p, &h, sizeof h); // x86-64 and aarch64 are little-endian, as the format says
    p += sizeof h;
    const std::size_t bytes = std::size_t{h.nonblank} * sizeof(Pixel);
    if (bytes > 0) std::memcpy(p, px, bytes);
    p += bytes;
    px += h.nonblank;
  }
  return out;
}

RleStream rle_parse(const std::uint8_t* data, std::size_t size) {
  RleStream out;
  std::size_t pos = 0;
  while (pos < size) {
    if (size - pos < sizeof(RunHeader))
      throw std::runtime_error(fmt::format(
          "RLE stream: truncated run header at byte {} ({} of 8 bytes left)", pos, size - pos));
    RunHeader h;
    std::memcpy(&h, data + pos, sizeof h);
    pos += sizeof h;
    if (h.blank == 0 && h.nonblank == 0)
      throw std::runtime_error(
          fmt::format("RLE stream: empty run header at byte {}", pos - sizeof h));
    const std::size_t need = std::size_t{h.nonblank} * sizeof(Pixel);
    if (size - pos < need)
      throw std::runtime_error(
          fmt::format("RLE stream: run at byte {} announces {} pixels, only {} bytes left",
                      pos - sizeof h, h.nonblank, size - pos));
    const std::size_t first = out.pixels.size();
    out.pixels.resize(first + h.nonblank);
    if (need > 0) std::memcpy(out.pixels.data() + first, data + pos, need);
    for (std::size_t i = first; i < out.pixels.size(); ++i) {
      const Pixel& p = out.pixels[i];
      const char* problem = is_blank(p) ? "a pixel of a non-blank run is blank" : pixel_problem(p);
      if (problem)
        throw std::runtime_error(fmt::format("RLE stream: pixel at byte {}: {}",
                                             pos + (i - first) * sizeof(Pixel), problem));
    }
    pos += need;
    out.runs.push_back(h);
  }
  return out;
}

} // namespace sortlast
