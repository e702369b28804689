#include "schedule.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <numeric>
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
  const int s = binary_swap_stages(n);
  if (s > levels())
    throw std::invalid_argument(
        fmt::format("visibility order has {} levels, {} processors need {}", levels(), n, s));
  // Sort key: for each level from the root down, 0 if the rank is on the near side.
  auto key = [&](int r) {
    int k = 0;
    for (int b = s - 1; b >= 0; --b) {
      const int bit = (r >> b) & 1;
      k = (k << 1) | (low_in_front(b) ? bit : 1 - bit);
    }
    return k;
  };
  std::vector<int> ranks(static_cast<std::size_t>(n));
  std::iota(ranks.begin(), ranks.end(), 0);
  std::sort(ranks.begin(), ranks.end(), [&](int a, int b) { return key(a) < key(b); });
  return ranks;
}

BinarySwapSchedule::BinarySwapSchedule(Splitting splitting, int width, int height, int n,
                                       VisibilityOrder order)
    : splitting_(splitting), width_(width), height_(height), n_(n), stages_(binary_swap_stages(n)),
      order_(std::move(order)) {
  if (width < 1 || height < 1)
    throw std::invalid_argument(fmt::format("schedule: screen {} x {} is empty", width, height));
  if (order_.levels() < stages_)
    throw std::invalid_argument(fmt::format(
        "schedule: visibility order has {} levels, n = {} needs {}", order_.levels(), n, stages_));
  owned_.assign(static_cast<std::size_t>(n), {});
  for (int r = 0; r < n; ++r) {
    auto& chain = owned_[static_cast<std::size_t>(r)];
    chain.push_back(Region::whole(width, height));
    for (int k = 1; k <= stages_; ++k) {
      Region low, high;
      if (splitting == Splitting::Block)
        split_block(chain.back(), (k - 1) % 2, low, high);
      else
        split_interleaved(chain.back(), low, high);
      chain.push_back(((r >> (k - 1)) & 1) ? high : low);
    }
  }
}

const Region& BinarySwapSchedule::owned_after(int rank, int stage) const {
  if (rank < 0 || rank >= n_ || stage < 0 || stage > stages_)
    throw std::out_of_range(fmt::format("schedule: rank {} stage {} out of range (n = {}, s = {})",
                                        rank, stage, n_, stages_));
  return owned_[static_cast<std::size_t>(rank)][static_cast<std::size_t>(stage)];
}

StageStep BinarySwapSchedule::step(int rank, int stage) const {
  if (stage < 1 || stage > stages_)
    throw std::out_of_range(fmt::format("schedule: stage {} outside [1, {}]", stage, stages_));
  StageStep st;
  st.partner = rank ^ (1 << (stage - 1));
  st.kept = owned_after(rank, stage);
  st.sent = owned_after(st.partner, stage);
  st.partner_depth = order_.partner_depth(rank, stage - 1);
  return st;
}

} // namespace sortlast
