#include "compositing/schedule.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

bool is_power_of_two(long long n) {
  return n >= 1 && (n & (n - 1)) == 0;
}

int binary_swap_stages(long long n) {
  if (!is_power_of_two(n))
    throw std::invalid_argument(
        fmt::format("binary swap needs n = 2^s processors (s >= 0), got n = {}", n));
  int s = 0;
  while ((1LL << s) < n)
    ++s;
  return s;
}

Depth VisibilityOrder::partner_depth(int rank, int level) const {
  const bool i_am_high = ((rank >> level) & 1) != 0;
  // The partner is on the low side exactly when I am on the high side.
  return (i_am_high == low_in_front(level)) ? Depth::ReceivedInFront : Depth::ReceivedBehind;
}

std::vector<int> VisibilityOrder::front_to_back(int n) const {
  return front_to_back(CompositingTree::binary(n));
}

std::vector<int> VisibilityOrder::front_to_back(const CompositingTree& tree) const {
  if (tree.depth() > levels())
    throw std::invalid_argument(fmt::format("visibility order has {} levels, {} processors need {}",
                                            levels(), tree.leaves(), tree.depth()));
  // Visit the root's children nearest first, recursively: within a node the children are slabs
  // along one axis, so their order is their rank order or its reverse.
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(tree.leaves()));
  std::function<void(int, int)> visit = [&](int level, int node) {
    if (level == 0) {
      out.push_back(tree.starts(0)[static_cast<std::size_t>(node)]);
      return;
    }
    const int first = tree.starts(level)[static_cast<std::size_t>(node)];
    const int last = tree.starts(level)[static_cast<std::size_t>(node) + 1];
    std::vector<int> children;
    for (int c = tree.node_index(first, level - 1);
         c < static_cast<int>(tree.starts(level - 1).size()) - 1 &&
         tree.starts(level - 1)[static_cast<std::size_t>(c)] < last;
         ++c)
      children.push_back(c);
    if (!low_in_front(level - 1)) std::reverse(children.begin(), children.end());
    for (int c : children)
      visit(level - 1, c);
  };
  visit(tree.depth(), 0);
  return out;
}

Schedule::Schedule(std::string name, int width, int height, CompositingTree tree,
                   VisibilityOrder order, std::vector<int> group_levels)
    : name_(std::move(name)), width_(width), height_(height), tree_(std::move(tree)),
      order_(std::move(order)), group_level_(std::move(group_levels)) {
  if (width < 1 || height < 1)
    throw std::invalid_argument(fmt::format("schedule: screen {} x {} is empty", width, height));
  if (order_.levels() < tree_.depth())
    throw std::invalid_argument(
        fmt::format("schedule: visibility order has {} levels, n = {} needs {}", order_.levels(),
                    tree_.leaves(), tree_.depth()));
  for (std::size_t k = 0; k < group_level_.size(); ++k)
    if (group_level_[k] <= (k ? group_level_[k - 1] : 0) || group_level_[k] > tree_.depth())
      throw std::logic_error(fmt::format("schedule {}: round {} groups at tree level {}", name_,
                                         k + 1, group_level_[k]));
  if (!group_level_.empty() && group_level_.back() != tree_.depth())
    throw std::logic_error(
        fmt::format("schedule {}: the last round does not span the root", name_));
  for (int k = 1; k <= rounds(); ++k) {
    // children of a round-k group: the level-group_level(k - 1) nodes inside it
    const std::vector<int>& groups = tree_.starts(group_level(k));
    const std::vector<int>& below = tree_.starts(group_level(k - 1));
    int widest = 1;
    for (std::size_t g = 0; g + 1 < groups.size(); ++g) {
      const auto first = std::lower_bound(below.begin(), below.end(), groups[g]);
      const auto last = std::lower_bound(below.begin(), below.end(), groups[g + 1]);
      widest = std::max(widest, static_cast<int>(last - first));
    }
    over_depth_ += widest - 1;
  }
  front_to_back_ = order_.front_to_back(tree_);
  position_.assign(front_to_back_.size(), 0);
  for (std::size_t i = 0; i < front_to_back_.size(); ++i)
    position_[static_cast<std::size_t>(front_to_back_[i])] = static_cast<int>(i);
}

void Schedule::set_owned(std::vector<std::vector<Region>> owned) {
  if (owned.size() != static_cast<std::size_t>(processors()))
    throw std::logic_error(fmt::format("schedule {}: regions for {} of {} processors", name_,
                                       owned.size(), processors()));
  for (const auto& chain : owned)
    if (chain.size() != static_cast<std::size_t>(rounds()) + 1)
      throw std::logic_error(fmt::format("schedule {}: a region chain of {} entries, {} rounds",
                                         name_, chain.size(), rounds()));
  owned_ = std::move(owned);
}

const Region& Schedule::owned_after(int rank, int k) const {
  if (rank < 0 || rank >= processors() || k < 0 || k > rounds())
    throw std::out_of_range(
        fmt::format("schedule: rank {} round {} out of range (n = {}, {} rounds)", rank, k,
                    processors(), rounds()));
  return owned_[static_cast<std::size_t>(rank)][static_cast<std::size_t>(k)];
}

Round Schedule::round(int rank, int k) const {
  if (k < 1 || k > rounds())
    throw std::out_of_range(fmt::format("schedule: round {} outside [1, {}]", k, rounds()));
  Round out;
  out.kept = owned_after(rank, k);
  const Region& before = owned_after(rank, k - 1);
  const int group = group_level(k), child = group_level(k - 1);
  const int my_child = tree_.node_index(rank, child);
  for (int q = tree_.node_first(rank, group); q < tree_.node_last(rank, group); ++q) {
    if (q == rank) continue;
    // every pixel is owned by one member of each child group before the round, and by one
    // member of the whole group after it: each new owner gets it from each child's old owner
    const Region give = intersect(before, owned_after(q, k));
    if (!give.empty()) out.sends.push_back({q, give});
    const Region take = intersect(owned_after(q, k - 1), out.kept);
    if (take.empty()) continue;
    const bool same_child = tree_.node_index(q, child) == my_child;
    out.receives.push_back(
        {q, take, same_child ? Depth::ReceivedBehind : depth_of(q, rank), same_child});
  }
  // own group's pixels first (onto blank); then the groups in front, nearest first; then the
  // groups behind, nearest first. Pieces of one group are disjoint: their order is immaterial.
  const auto pos = [&](const Receive& r) { return position_[static_cast<std::size_t>(r.from)]; };
  const int me = position_[static_cast<std::size_t>(rank)];
  std::stable_sort(out.receives.begin(), out.receives.end(),
                   [&](const Receive& a, const Receive& b) {
                     const auto key = [&](const Receive& r) {
                       const int p = pos(r);
                       if (r.replaces) return std::pair<int, int>{0, p};
                       if (p < me) return std::pair<int, int>{1, me - p};
                       return std::pair<int, int>{2, p - me};
                     };
                     return key(a) < key(b);
                   });
  return out;
}

} // namespace sortlast
