#pragma once
// A subimage kept sparse: its bounding rectangle, one span per row inside it (the MBR) and only
// the pixels inside the spans. Memory is proportional to the covered area, not to the screen.
#include "compositing/bounding.hpp"
#include "compositing/image.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace sortlast {

class SparseSubimage {
public:
  SparseSubimage() = default;
  // From a dense rectangle of pixels covering `rect` of a width x height screen (row-major).
  static SparseSubimage from_rect(int width, int height, const Rect& rect,
                                  const Pixel* rect_pixels);
  static SparseSubimage from_rect(int width, int height, const Rect& rect,
                                  const std::vector<Pixel>& rect_pixels) {
    return from_rect(width, height, rect, rect_pixels.data());
  }
  static SparseSubimage from_image(const Image& image);

  int width() const { return width_; }
  int height() const { return height_; }
  const Rect& br() const { return br_; }
  // Span of row y (empty outside the BR).
  Span span(int y) const;
  // The pixels of span(y), span(y).width() of them (null for an empty span).
  const Pixel* span_pixels(int y) const;
  std::int64_t br_area() const { return br_.area(); }
  std::int64_t mbr_area() const { return static_cast<std::int64_t>(pixels_.size()); }
  std::uint64_t nonblank() const;
  Image to_dense() const;
  // Throws std::invalid_argument naming `what` and the first invalid stored pixel (the blank
  // pixels outside the spans are valid by construction). O(stored pixels), not O(screen).
  void validate(const std::string& what) const;
  // The MBR of the whole screen and the work counters of building it by scanning the dense
  // screen (compute_mbr), from the stored pixels alone: identical spans and counters.
  RowSpans scan_mbr(WorkCounters& counters) const;

  // Binary form for the on-disk cache; read throws std::runtime_error on a malformed stream.
  void write(std::ostream& out) const;
  static SparseSubimage read(std::istream& in);

private:
  int width_ = 0, height_ = 0;
  Rect br_;
  std::vector<Span> spans_;            // rows br_.y0 .. br_.y1 - 1
  std::vector<std::uint64_t> offsets_; // first pixel of each row in pixels_
  std::vector<Pixel> pixels_;
};

} // namespace sortlast
