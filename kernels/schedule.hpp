#pragma once
// Binary-swap schedules for n = 2^s processors. At stage k (1..s) processor r pairs with
// r XOR 2^(k-1); the processor whose bit k-1 is 0 keeps the low half (block) or the even rows
// (interleaved) of the region it owns, and sends the other half.
//
// Visibility: processors are the leaves of a k-d tree whose level for bit b separates the two
// sub-volumes that meet at stage b+1 (bit s-1 is the root split, bit 0 the deepest). The
// decomposition (scene code) guarantees this; the schedule only needs, per level, whether the
// low side of that split plane faces the eye.
#include "method.hpp"
#include "over.hpp"
#include "region.hpp"

#include <vector>

namespace sortlast {

bool is_power_of_two(long long n);
// log2(n); throws std::invalid_argument naming n if it is not a power of two >= 1.
int binary_swap_stages(long long n);

class VisibilityOrder {
public:
  VisibilityOrder() = default;
  // low_in_front[b]: the low side (bit b = 0) of the level-b split plane is nearer the eye.
  explicit VisibilityOrder(std::vector<bool> low_in_front)
      : low_in_front_(std::move(low_in_front)) {}
  static VisibilityOrder uniform(int stages, bool low_in_front) {
    return VisibilityOrder(std::vector<bool>(static_cast<std::size_t>(stages), low_in_front));
  }
  int levels() const { return static_cast<int>(low_in_front_.size()); }
  bool low_in_front(int level) const { return low_in_front_.at(static_cast<std::size_t>(level)); }
  // Whether the partner of `rank` across the level split lies in front of it.
  Depth partner_depth(int rank, int level) const;
  // All n ranks, nearest first.
  std::vector<int> front_to_back(int n) const;

private:
  std::vector<bool> low_in_front_;
};

struct StageStep {
  int partner = 0;
  Region kept; // what this processor owns after the stage
  Region sent; // what it hands to its partner (the partner's kept region)
  Depth partner_depth = Depth::ReceivedBehind;
};

class BinarySwapSchedule {
public:
  // Throws std::invalid_argument if n is not a power of two or the order has too few levels.
  BinarySwapSchedule(Splitting splitting, int width, int height, int n, VisibilityOrder order);

  int processors() const { return n_; }
  int stages() const { return stages_; }
  int width() const { return width_; }
  int height() const { return height_; }
  Splitting splitting() const { return splitting_; }
  const VisibilityOrder& order() const { return order_; }

  // stage in [1, stages()]
  StageStep step(int rank, int stage) const;
  // Region owned before stage 1 (the whole screen) or after stage k.
  const Region& owned_after(int rank, int stage) const;
  const Region& final_region(int rank) const { return owned_after(rank, stages_); }

private:
  Splitting splitting_;
  int width_, height_, n_, stages_;
  VisibilityOrder order_;
  std::vector<std::vector<Region>> owned_; // [rank][stage], stage 0 = whole screen
};

} // namespace sortlast
