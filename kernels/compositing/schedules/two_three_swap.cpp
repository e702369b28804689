// 2-3 swap (Yu, Wang and Ma, SC08): any n. The tree groups processors in pairs (a triple where a
// level has an odd count); at round k the L processors of a level-k node split the screen
// into L bands of rows. Bands are dealt in the order of where each member's previous band
// starts (ties: child order), so a member's new band lies inside its old one wherever the
// sizes allow it: for n = 2^s every band nests (it is binary swap splitting rows only). Where
// a new band reaches outside the old one, the member of its own child group that owned those
// rows sends them (Receive::replaces).
#include "compositing/schedules/registry.hpp"

#include <algorithm>
#include <numeric>

namespace sortlast {

namespace {
class TwoThreeSchedule final : public Schedule {
public:
  TwoThreeSchedule(const CompositingTree& tree, const ScheduleRequest& q)
      : Schedule("23swap", q.width, q.height, tree, q.order(tree), one_round_per_level(tree)) {
    const CompositingTree& t = this->tree();
    std::vector<std::vector<Region>> owned(static_cast<std::size_t>(q.n),
                                           {Region::whole(q.width, q.height)});
    for (int k = 1; k <= rounds(); ++k) {
      const std::vector<int>& starts = t.starts(k);
      for (std::size_t g = 0; g + 1 < starts.size(); ++g) {
        std::vector<int> members(static_cast<std::size_t>(starts[g + 1] - starts[g]));
        std::iota(members.begin(), members.end(), starts[g]);
        const auto key = [&](int r) {
          const Region& before = owned[static_cast<std::size_t>(r)].back();
          return std::pair<int, int>{before.empty() ? q.height : before.y_first,
                                     t.node_index(r, k - 1)};
        };
        std::stable_sort(members.begin(), members.end(),
                         [&](int a, int b) { return key(a) < key(b); });
        std::vector<Region> next(members.size());
        for (std::size_t i = 0; i < members.size(); ++i)
          next[i] = split_block_piece(Region::whole(q.width, q.height), 1,
                                      static_cast<int>(members.size()), static_cast<int>(i));
        for (std::size_t i = 0; i < members.size(); ++i)
          owned[static_cast<std::size_t>(members[i])].push_back(next[i]);
      }
    }
    set_owned(std::move(owned));
  }
};
} // namespace

std::unique_ptr<Schedule> make_twothree(std::string_view name, const ScheduleRequest& q) {
  if (name != "23swap") return nullptr;
  const CompositingTree tree = CompositingTree::two_three(q.n);
  return std::make_unique<TwoThreeSchedule>(tree, q);
}

} // namespace sortlast
