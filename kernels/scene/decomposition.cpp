#include "scene/decomposition.hpp"

namespace sortlast {

KdDecomposition::KdDecomposition(const Box3& volume, int n)
    : KdDecomposition(volume, CompositingTree::binary(n)) {}

KdDecomposition::KdDecomposition(const Box3& volume, CompositingTree tree)
    : volume_(volume), tree_(std::move(tree)) {
  const int depth = tree_.depth();
  boxes_.assign(static_cast<std::size_t>(depth) + 1, {});
  boxes_[static_cast<std::size_t>(depth)] = {volume_};
  for (int l = depth; l >= 1; --l) {
    const auto a = static_cast<std::size_t>(tree_.axis(l));
    const std::vector<int>& starts = tree_.starts(l);
    const std::vector<int>& below = tree_.starts(l - 1);
    auto& children = boxes_[static_cast<std::size_t>(l - 1)];
    children.resize(below.size() - 1);
    for (std::size_t node = 0; node + 1 < starts.size(); ++node) {
      const Box3& box = boxes_[static_cast<std::size_t>(l)][node];
      const long long first = starts[node], total = starts[node + 1] - first;
      const long long extent = box.hi[a] - box.lo[a];
      // slab c spans the share of the node's leaves before it (midpoint for two equal halves)
      for (auto c = static_cast<std::size_t>(tree_.node_index(starts[node], l - 1));
           c + 1 < below.size() && below[c] < starts[node + 1]; ++c) {
        Box3 slab = box;
        slab.lo[a] = box.lo[a] + static_cast<int>(extent * (below[c] - first) / total);
        slab.hi[a] = box.lo[a] + static_cast<int>(extent * (below[c + 1] - first) / total);
        children[c] = slab;
      }
    }
  }
  leaves_ = boxes_[0];
}

Box3 KdDecomposition::subtree(int rank, int level) const {
  return boxes_.at(static_cast<std::size_t>(level))
      .at(static_cast<std::size_t>(tree_.node_index(rank, level)));
}

VisibilityOrder KdDecomposition::visibility(const std::array<float, 3>& direction) const {
  std::vector<bool> low_in_front(static_cast<std::size_t>(tree_.depth()));
  for (int l = 1; l <= tree_.depth(); ++l)
    low_in_front[static_cast<std::size_t>(l - 1)] =
        direction[static_cast<std::size_t>(tree_.axis(l))] >= 0.0f;
  return VisibilityOrder(low_in_front);
}

} // namespace sortlast
