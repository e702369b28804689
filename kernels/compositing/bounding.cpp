#include "compositing/bounding.hpp"

namespace sortlast {

Span scan_row(const Pixel* row, int x0, int x1, WorkCounters& counters) {
  int first = x0;
  while (first < x1 && is_blank(row[first]))
    ++first;
  counters.scanned += static_cast<std::uint64_t>(first - x0);
  if (first == x1) return {};
  counters.scanned += 1; // the non-blank pixel that stopped the scan
  int last = x1 - 1;
  while (last > first && is_blank(row[last]))
    --last;
  counters.scanned += static_cast<std::uint64_t>(x1 - last); // includes the pixel at `last`
  if (last == first) counters.scanned -= 1; // that pixel was already counted from the left
  return {first, last + 1};
}

RowSpans compute_mbr(const Image& image, const Region& region, WorkCounters& counters) {
  RowSpans mbr(image.height());
  if (region.empty()) return mbr;
  for (int j = 0; j < region.rows; ++j) {
    const int y = region.row_y(j);
    mbr[y] = scan_row(image.row(y), region.x0, region.x1, counters);
  }
  return mbr;
}

Rect compute_br(const Image& image, const Region& region, WorkCounters& counters) {
  return hull(compute_mbr(image, region, counters), region);
}

Rect hull(const RowSpans& mbr, const Region& region) {
  Rect r = Rect::empty_rect();
  for (int j = 0; j < region.rows; ++j) {
    const int y = region.row_y(j);
    const Span s = intersect(mbr[y], region.x0, region.x1);
    if (!s.empty()) r = unite(r, Rect{s.x0, y, s.x1, y + 1});
  }
  return r;
}

} // namespace sortlast
