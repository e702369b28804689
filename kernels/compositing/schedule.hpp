#pragma once
// The seam every compositing algorithm goes through. A schedule tells each processor, round by
// round, which regions to send to whom, which regions to receive from whom (in the order they
// must be composited) and which region it keeps. The compositor, the SimGrid actor, the dag
// model, the work trace and the calibration consume rounds; only the files under schedules/
// know how an algorithm groups processors and splits the screen.
//
// Visibility: processors are the leaves of a CompositingTree (compositing_tree.hpp). At round k
// every processor works inside one node of the tree (its group); what it receives comes from the
// other children of that node, each a convex sub-volume, and the view orders those children
// along the node's split axis. VisibilityOrder holds, per tree level, whether the lower-ranked
// side faces the eye; a schedule turns that into the depth of every message it receives.
#include "compositing/compositing_tree.hpp"
#include "compositing/over.hpp"
#include "compositing/region.hpp"

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sortlast {

bool is_power_of_two(long long n);
// log2(n); throws std::invalid_argument naming n if it is not a power of two >= 1.
int binary_swap_stages(long long n);

class VisibilityOrder {
public:
  VisibilityOrder() = default;
  // low_in_front[l - 1]: at tree level l, children of lower rank lie nearer the eye.
  explicit VisibilityOrder(std::vector<bool> low_in_front)
      : low_in_front_(std::move(low_in_front)) {}
  static VisibilityOrder uniform(int levels, bool low_in_front) {
    return VisibilityOrder(std::vector<bool>(static_cast<std::size_t>(levels), low_in_front));
  }
  int levels() const { return static_cast<int>(low_in_front_.size()); }
  bool low_in_front(int level) const { return low_in_front_.at(static_cast<std::size_t>(level)); }
  // Binary trees: whether the partner of `rank` across the split of bit `level` lies in front.
  Depth partner_depth(int rank, int level) const;
  // All ranks, nearest first: for the binary tree of n, and for any tree.
  std::vector<int> front_to_back(int n) const;
  std::vector<int> front_to_back(const CompositingTree& tree) const;

private:
  std::vector<bool> low_in_front_;
};

// What a processor sends in one round: to whom, and which of its pixels.
struct Send {
  int to = 0;
  Region region;
};
// What it receives: from whom, where the pixels go, and which side of its own pixels they lie
// on. `replaces`: the sender holds the processor's own group's pixels there (the processor
// never owned them, so its own are stale); they are written onto blank pixels.
struct Receive {
  int from = 0;
  Region region;
  Depth depth = Depth::ReceivedBehind;
  bool replaces = false;
};
struct Round {
  Region kept;                   // what the processor owns after the round
  std::vector<Send> sends;       // in posting order
  std::vector<Receive> receives; // in compositing order
};

class Schedule {
public:
  virtual ~Schedule() = default;
  Schedule(const Schedule&) = delete;
  Schedule& operator=(const Schedule&) = delete;

  const std::string& name() const { return name_; }
  int processors() const { return tree_.leaves(); }
  int rounds() const { return static_cast<int>(group_level_.size()); }
  int width() const { return width_; }
  int height() const { return height_; }
  const CompositingTree& tree() const { return tree_; }
  const VisibilityOrder& order() const { return order_; }
  // The most over operations a pixel goes through on its way to the final image: per round, one
  // fewer than the children of the round's group (the pieces are composited one at a time).
  int over_depth() const { return over_depth_; }
  // Ranks nearest first for this schedule's tree and order.
  const std::vector<int>& front_to_back() const { return front_to_back_; }

  // round in [1, rounds()]. The default derives every message from the regions owned before
  // and after the round inside the round's group (schedules may compute it faster).
  virtual Round round(int rank, int k) const;
  // Region owned before round 1 (the whole screen, k = 0) or after round k.
  const Region& owned_after(int rank, int k) const;
  const Region& final_region(int rank) const { return owned_after(rank, rounds()); }

protected:
  // `group_levels[k - 1]`: the tree level whose nodes are round k's groups (increasing, the
  // last one the root). Throws std::invalid_argument if the order has too few levels.
  Schedule(std::string name, int width, int height, CompositingTree tree, VisibilityOrder order,
           std::vector<int> group_levels);
  // Called by the derived constructor: owned[rank][k], k = 0..rounds() (k = 0: whole screen).
  void set_owned(std::vector<std::vector<Region>> owned);
  int group_level(int k) const {
    return k == 0 ? 0 : group_level_[static_cast<std::size_t>(k - 1)];
  }
  Depth depth_of(int from, int rank) const {
    return position_[static_cast<std::size_t>(from)] < position_[static_cast<std::size_t>(rank)]
               ? Depth::ReceivedInFront
               : Depth::ReceivedBehind;
  }

private:
  std::string name_;
  int width_, height_;
  CompositingTree tree_;
  VisibilityOrder order_;
  std::vector<int> group_level_;
  std::vector<int> front_to_back_, position_; // position_[rank]: index in front_to_back_
  int over_depth_ = 0;
  std::vector<std::vector<Region>> owned_;
};

// Round k groups at tree level k: one round per level (binary swap, 2-3 swap, tree reduction).
inline std::vector<int> one_round_per_level(const CompositingTree& tree) {
  std::vector<int> levels;
  for (int l = 1; l <= tree.depth(); ++l)
    levels.push_back(l);
  return levels;
}

// What a schedule needs besides its name: the screen, n, and the view's order for its tree.
using OrderForTree = std::function<VisibilityOrder(const CompositingTree&)>;
struct ScheduleRequest {
  int width = 0, height = 0, n = 1;
  OrderForTree order;
};
// Any order will do (for the tree, the regions and message sizes on dense images).
inline OrderForTree rank_order(bool low_in_front = true) {
  return [low_in_front](const CompositingTree& t) {
    return VisibilityOrder::uniform(t.depth(), low_in_front);
  };
}

} // namespace sortlast
