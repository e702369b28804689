#pragma once
// Run-length encoding of blank runs only (the study's RLE). A stream is a sequence of runs; each
// run has a header (blank count, then non-blank count, two uint32) followed by its non-blank
// pixels, sent as they are. The stream walks a Footprint in order, so runs may cross rows.
//
// Size of a stream with r runs and m non-blank pixels: 8 r + 16 m bytes. Consecutive runs are
// always separated by at least one blank, so for N footprint pixels:
//   * worst case over all images: 16 N + 8 (all dense: one header, N pixels; raw + 8 bytes),
//   * alternating blank/non-blank, starting non-blank: 8 ceil(N/2) + 16 ceil(N/2) (+ 8 when N
//     is even for the trailing blank), i.e. 24 bytes per non-blank pixel, the worst ratio of
//     bytes to useful pixels,
//   * all blank: 8 (one header), empty footprint: 0.
#include "compositing/counters.hpp"
#include "compositing/footprint.hpp"
#include "compositing/image.hpp"
#include "compositing/over.hpp"

#include <cstdint>
#include <vector>

namespace sortlast {

struct RunHeader {
  std::uint32_t blank = 0;
  std::uint32_t nonblank = 0;
};
constexpr std::uint64_t kRunHeaderBytes = sizeof(RunHeader);
static_assert(kRunHeaderBytes == 8, "run headers are two uint32");

struct RleStream {
  std::vector<RunHeader> runs;
  std::vector<Pixel> pixels; // the non-blank pixels of all runs, in order
  std::uint64_t bytes() const {
    return kRunHeaderBytes * runs.size() + static_cast<std::uint64_t>(kPixelBytes) * pixels.size();
  }
};

// Tight upper bound on bytes() for a footprint of `pixels` pixels (see the header comment).
std::uint64_t rle_worst_case_bytes(std::uint64_t pixels);
// Exact bytes() of the alternating pattern (non-blank, blank, non-blank, ...).
std::uint64_t rle_alternating_bytes(std::uint64_t pixels);

// `written_rows` (one flag per screen row, or null: all written) names the rows that may hold
// non-blank pixels: the others are encoded as blank without being read, because reading a page
// never written makes it resident on some kernels (pixel_buffer.hpp). Same stream, same counters.
RleStream rle_encode(const Image& image, const Footprint& footprint, WorkCounters& counters,
                     const std::vector<std::uint8_t>* written_rows = nullptr);
// Same, into a caller-owned buffer whose capacity is reused: fresh pages are expensive (on the
// VMs this was measured on, faulting in a 64 MiB buffer costs more than encoding it), so a
// long-lived send buffer is what a real implementation keeps.
void rle_encode(const Image& image, const Footprint& footprint, RleStream& out,
                WorkCounters& counters, const std::vector<std::uint8_t>* written_rows = nullptr);

// Checks that the stream covers the footprint exactly and that its pixel count matches its
// headers; throws std::runtime_error naming the problem. Does not touch any image.
void rle_validate(const RleStream& stream, const Footprint& footprint);

// Decodes and composites in one pass, straight from the stream: blank runs are skipped,
// non-blank runs go through over against `local`. Validates first, so a corrupt stream leaves
// `local` untouched.
void rle_decode_composite(const RleStream& stream, const Footprint& footprint, Image& local,
                          Depth received_depth, WorkCounters& counters);

// Wire format: for each run, its header (little-endian uint32 pair) then its pixels.
std::vector<std::uint8_t> rle_serialize(const RleStream& stream);
// Parses the wire format; throws std::runtime_error on a truncated or inconsistent stream.
RleStream rle_parse(const std::uint8_t* data, std::size_t size);

} // namespace sortlast
