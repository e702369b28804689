#include "compositing/footprint.hpp"

namespace sortlast {

namespace {
void add_segment(Footprint& f, int j, int y, int x0, int x1) {
  if (x1 <= x0) return;
  f.segments.push_back({y, x0, x1});
  f.pixels += static_cast<std::uint64_t>(x1 - x0);
  f.bounds = unite(f.bounds, Rect{x0, y, x1, y + 1});
  if (f.last_row_index < f.first_row_index) f.first_row_index = j;
  f.last_row_index = j;
}
} // namespace

Footprint make_footprint(const Region& region, RectMode mode, const Rect& br, const RowSpans& mbr) {
  Footprint f;
  if (region.empty()) return f;
  int j0 = 0, j1 = region.rows;
  int x0 = region.x0, x1 = region.x1;
  if (mode == RectMode::Single) {
    region.row_range(br.y0, br.y1, j0, j1);
    x0 = std::max(x0, br.x0);
    x1 = std::min(x1, br.x1);
    if (br.empty()) j1 = j0;
  }
  f.segments.reserve(static_cast<std::size_t>(j1 - j0));
  for (int j = j0; j < j1; ++j) {
    const int y = region.row_y(j);
    if (mode == RectMode::Multiple) {
      const Span s = intersect(mbr[y], region.x0, region.x1);
      add_segment(f, j, y, s.x0, s.x1);
    } else {
      add_segment(f, j, y, x0, x1);
    }
  }
  return f;
}

std::uint64_t geometry_bytes(RectMode mode, const Footprint& footprint) {
  switch (mode) {
  case RectMode::None:
    return 0;
  case RectMode::Single:
    return 4 * sizeof(std::int32_t);
  case RectMode::Multiple: {
    const auto rows = static_cast<std::uint64_t>(
        std::max(0, footprint.last_row_index - footprint.first_row_index + 1));
    return 2 * sizeof(std::int32_t) + rows * 2 * sizeof(std::int32_t);
  }
  }
  return 0;
}

} // namespace sortlast
