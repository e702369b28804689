// Tree reduction, the naive baseline: at round k the first processor of every level-k node of
// the standard tree (pairs, a triple where a level has an odd count) receives the whole images
// of the first processors of its other children and composites them; the others fall idle.
// Processor 0 ends with the whole screen. Any n.
#include "compositing/schedules/registry.hpp"

namespace sortlast {

namespace {
class TreeSchedule final : public Schedule {
public:
  TreeSchedule(const CompositingTree& tree, const ScheduleRequest& q)
      : Schedule("tree", q.width, q.height, tree, q.order(tree), one_round_per_level(tree)) {
    std::vector<std::vector<Region>> owned(static_cast<std::size_t>(q.n));
    for (int r = 0; r < q.n; ++r)
      for (int k = 0; k <= rounds(); ++k)
        owned[static_cast<std::size_t>(r)].push_back(
            this->tree().node_first(r, k) == r ? Region::whole(q.width, q.height) : Region{});
    set_owned(std::move(owned));
  }
};
} // namespace

std::unique_ptr<Schedule> make_tree(std::string_view name, const ScheduleRequest& q) {
  if (name != "tree") return nullptr;
  const CompositingTree tree = CompositingTree::standard(q.n);
  return std::make_unique<TreeSchedule>(tree, q);
}

} // namespace sortlast
