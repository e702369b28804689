#include "region.hpp"

#include <stdexcept>

namespace sortlast {

void split_block(const Region& r, int axis, Region& low, Region& high) {
  low = r;
  high = r;
  if (axis == 0) {
    const int mid = r.x0 + (r.width() + 1) / 2;
    low.x1 = mid;
    high.x0 = mid;
  } else if (axis == 1) {
    const int low_rows = (r.rows + 1) / 2;
    low.rows = low_rows;
    high.y_first = r.y_first + low_rows * r.y_step;
    high.rows = r.rows - low_rows;
  } else {
    throw std::invalid_argument("split_block: axis must be 0 (x) or 1 (y)");
  }
}

void split_interleaved(const Region& r, Region& even, Region& odd) {
  even = r;
  odd = r;
  even.y_step = odd.y_step = r.y_step * 2;
  even.rows = (r.rows + 1) / 2;
  odd.rows = r.rows / 2;
  odd.y_first = r.y_first + r.y_step;
}

} // namespace sortlast
