#include "decomposition.hpp"

namespace sortlast {

void split_box(const Box3& box, int axis, Box3& low, Box3& high) {
  const auto a = static_cast<std::size_t>(axis);
  const int mid = box.lo[a] + (box.hi[a] - box.lo[a]) / 2;
  low = high = box;
  low.hi[a] = mid;
  high.lo[a] = mid;
}

KdDecomposition::KdDecomposition(const Box3& volume, int n)
    : volume_(volume), stages_(binary_swap_stages(n)) {
  leaves_.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r)
    leaves_[static_cast<std::size_t>(r)] = subtree(r, 0);
}

Box3 KdDecomposition::subtree(int rank, int bit) const {
  Box3 box = volume_;
  for (int b = stages_ - 1; b >= bit; --b) {
    Box3 low, high;
    split_box(box, axis_of_bit(b), low, high);
    box = ((rank >> b) & 1) ? high : low;
  }
  return box;
}

VisibilityOrder KdDecomposition::visibility(const std::array<float, 3>& direction) const {
  std::vector<bool> low_in_front(static_cast<std::size_t>(stages_));
  for (int b = 0; b < stages_; ++b)
    low_in_front[static_cast<std::size_t>(b)] =
        direction[static_cast<std::size_t>(axis_of_bit(b))] >= 0.0f;
  return VisibilityOrder(low_in_front);
}

} // namespace sortlast
