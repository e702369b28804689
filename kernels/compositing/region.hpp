#pragma once
// Screen geometry. A Rect is a half-open pixel rectangle. A Region is the set of screen pixels a
// processor is responsible for during binary swap: a column range [x0, x1) times an arithmetic
// progression of rows y_first + j * y_step, j in [0, rows). Block splitting keeps y_step = 1;
// interleaved splitting doubles y_step at every stage. One type serves both schedules.
#include <algorithm>
#include <cstdint>

namespace sortlast {

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0; // [x0, x1) x [y0, y1)

  bool empty() const { return x1 <= x0 || y1 <= y0; }
  std::int64_t area() const { return empty() ? 0 : static_cast<std::int64_t>(x1 - x0) * (y1 - y0); }
  static Rect empty_rect() { return {}; }
};

inline bool operator==(const Rect& a, const Rect& b) {
  if (a.empty() && b.empty()) return true;
  return a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1;
}

// O(1). The empty rectangle is the identity of unite and absorbing for intersect.
inline Rect intersect(const Rect& a, const Rect& b) {
  const Rect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
               std::min(a.y1, b.y1)};
  return r.empty() ? Rect::empty_rect() : r;
}
inline Rect unite(const Rect& a, const Rect& b) {
  if (a.empty()) return b.empty() ? Rect::empty_rect() : b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

struct Region {
  int x0 = 0, x1 = 0;
  int y_first = 0, y_step = 1, rows = 0;

  static Region whole(int width, int height) { return {0, width, 0, 1, height}; }
  bool empty() const { return rows <= 0 || x1 <= x0; }
  int width() const { return std::max(0, x1 - x0); }
  int row_y(int j) const { return y_first + j * y_step; }
  std::int64_t area() const { return empty() ? 0 : static_cast<std::int64_t>(width()) * rows; }
  bool contains_row(int y) const {
    if (rows <= 0 || y < y_first) return false;
    const int d = y - y_first;
    return d % y_step == 0 && d / y_step < rows;
  }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && contains_row(y); }
  // The smallest rectangle holding the region.
  Rect bounds() const {
    if (empty()) return Rect::empty_rect();
    return {x0, y_first, x1, row_y(rows - 1) + 1};
  }
  // Index range [j0, j1) of the region's rows that fall in [y0, y1).
  void row_range(int y0, int y1, int& j0, int& j1) const;
};

inline bool operator==(const Region& a, const Region& b) {
  return a.x0 == b.x0 && a.x1 == b.x1 && a.y_first == b.y_first && a.y_step == b.y_step &&
         a.rows == b.rows;
}

inline void Region::row_range(int y0, int y1, int& j0, int& j1) const {
  // first j with row_y(j) >= y0, first j with row_y(j) >= y1 (ceil divisions, clamped)
  // (in 64 bits: y may be any int a caller was handed, y_first + y_step - 1 must not overflow)
  auto first_at_or_after = [&](int y) {
    if (y <= y_first) return 0;
    const std::int64_t j = (std::int64_t(y) - y_first + y_step - 1) / y_step;
    return static_cast<int>(std::min<std::int64_t>(j, rows));
  };
  j0 = first_at_or_after(y0);
  j1 = std::max(j0, first_at_or_after(y1));
}

// Block splitting: cut along x (axis 0) or y (axis 1) into a low half and a high half.
// For an odd extent the low half gets the extra column/row.
void split_block(const Region& r, int axis, Region& low, Region& high);
// Interleaved splitting: rows of even index go to `even`, rows of odd index to `odd`.
void split_interleaved(const Region& r, Region& even, Region& odd);
// Piece i of k of a block split along `axis`: pieces differ by at most one column/row, the
// lower ones get the extra (k = 2 is split_block).
Region split_block_piece(const Region& r, int axis, int k, int i);
// The pixels two regions share, as a region (rows in both progressions, columns in both ranges).
Region intersect(const Region& a, const Region& b);

} // namespace sortlast
