#include "compositing/schedules/binary_swap.hpp"

#include "compositing/schedules/registry.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

BinarySwapSchedule::BinarySwapSchedule(Splitting splitting, int width, int height, int n,
                                       VisibilityOrder order)
    : Schedule(splitting == Splitting::Block ? "bswap-block" : "bswap-interleaved", width, height,
               CompositingTree::binary(n), std::move(order),
               one_round_per_level(CompositingTree::binary(n))),
      splitting_(splitting) {
  std::vector<std::vector<Region>> owned(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    auto& chain = owned[static_cast<std::size_t>(r)];
    chain.push_back(Region::whole(width, height));
    for (int k = 1; k <= stages(); ++k) {
      Region low, high;
      if (splitting == Splitting::Block)
        split_block(chain.back(), (k - 1) % 2, low, high);
      else
        split_interleaved(chain.back(), low, high);
      chain.push_back(((r >> (k - 1)) & 1) ? high : low);
    }
  }
  set_owned(std::move(owned));
}

StageStep BinarySwapSchedule::step(int rank, int stage) const {
  if (stage < 1 || stage > stages())
    throw std::out_of_range(fmt::format("schedule: stage {} outside [1, {}]", stage, stages()));
  StageStep st;
  st.partner = rank ^ (1 << (stage - 1));
  st.kept = owned_after(rank, stage);
  st.sent = owned_after(st.partner, stage);
  st.partner_depth = order().partner_depth(rank, stage - 1);
  return st;
}

Round BinarySwapSchedule::round(int rank, int k) const {
  const StageStep st = step(rank, k);
  Round r;
  r.kept = st.kept;
  r.sends.push_back({st.partner, st.sent});
  r.receives.push_back({st.partner, st.kept, st.partner_depth, false});
  return r;
}

std::unique_ptr<Schedule> make_bswap(std::string_view name, const ScheduleRequest& q) {
  Splitting sp;
  if (name == "bswap-block")
    sp = Splitting::Block;
  else if (name == "bswap-interleaved")
    sp = Splitting::Interleaved;
  else
    return nullptr;
  binary_swap_stages(q.n); // the error names n before any tree is built
  const CompositingTree tree = CompositingTree::binary(q.n);
  return std::make_unique<BinarySwapSchedule>(sp, q.width, q.height, q.n, q.order(tree));
}

} // namespace sortlast
