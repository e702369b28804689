// Direct send: one round in which every processor sends every other the band of rows that
// processor will own (its subimage clipped to it), and composites the n - 1 bands it receives
// in depth order. Any n; the tree only orders the processors (the standard tree).
#include "compositing/schedules/registry.hpp"

namespace sortlast {

namespace {
class DirectSendSchedule final : public Schedule {
public:
  DirectSendSchedule(const CompositingTree& tree, const ScheduleRequest& q)
      : Schedule("directsend", q.width, q.height, tree, q.order(tree),
                 q.n > 1 ? std::vector<int>{tree.depth()} : std::vector<int>{}) {
    std::vector<std::vector<Region>> owned(static_cast<std::size_t>(q.n));
    for (int r = 0; r < q.n; ++r) {
      owned[static_cast<std::size_t>(r)].push_back(Region::whole(q.width, q.height));
      if (q.n > 1)
        owned[static_cast<std::size_t>(r)].push_back(
            split_block_piece(Region::whole(q.width, q.height), 1, q.n, r));
    }
    set_owned(std::move(owned));
  }
};
} // namespace

std::unique_ptr<Schedule> make_directsend(std::string_view name, const ScheduleRequest& q) {
  if (name != "directsend") return nullptr;
  return std::make_unique<DirectSendSchedule>(CompositingTree::standard(q.n), q);
}

} // namespace sortlast
