#pragma once
// Bounding rectangles of the non-blank pixels: a single rectangle (BR) and one span per
// scanline (MBR). Building either scans the pixels once, O(A); updating after a merge is O(1)
// for the BR and O(rows) for the MBR.
#include "compositing/counters.hpp"
#include "compositing/image.hpp"
#include "compositing/region.hpp"

#include <vector>

namespace sortlast {

struct Span {
  int x0 = 0, x1 = 0; // [x0, x1)
  bool empty() const { return x1 <= x0; }
  int width() const { return empty() ? 0 : x1 - x0; }
};
inline Span intersect(const Span& a, int x0, int x1) {
  const Span s{std::max(a.x0, x0), std::min(a.x1, x1)};
  return s.empty() ? Span{} : s;
}
inline Span unite(const Span& a, const Span& b) {
  if (a.empty()) return b.empty() ? Span{} : b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::max(a.x1, b.x1)};
}

// The MBR: spans[y] encloses the non-blank pixels of screen row y. Only rows of the region a
// processor currently owns are meaningful; the others are kept empty.
struct RowSpans {
  std::vector<Span> spans;
  explicit RowSpans(int height = 0) : spans(static_cast<std::size_t>(height)) {}
  Span& operator[](int y) { return spans[static_cast<std::size_t>(y)]; }
  const Span& operator[](int y) const { return spans[static_cast<std::size_t>(y)]; }
};

// Span of the non-blank pixels of row[x0, x1): scans from both ends, counts examined pixels.
Span scan_row(const Pixel* row, int x0, int x1, WorkCounters& counters);

RowSpans compute_mbr(const Image& image, const Region& region, WorkCounters& counters);
Rect compute_br(const Image& image, const Region& region, WorkCounters& counters);
// The rectangle enclosing the spans of the region's rows.
Rect hull(const RowSpans& mbr, const Region& region);

} // namespace sortlast
