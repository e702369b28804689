#pragma once
// Binary swap for n = 2^s processors (the study's schedule). At stage k (1..s) processor r pairs
// with r XOR 2^(k-1); the one whose bit k-1 is 0 keeps the low half (block: alternating x, y)
// or the even rows (interleaved) of the region it owns and sends the other half. The groups of
// stage k are the level-k nodes of the binary tree.
#include "compositing/method.hpp"
#include "compositing/schedule.hpp"

namespace sortlast {

struct StageStep {
  int partner = 0;
  Region kept; // what this processor owns after the stage
  Region sent; // what it hands to its partner (the partner's kept region)
  Depth partner_depth = Depth::ReceivedBehind;
};

class BinarySwapSchedule final : public Schedule {
public:
  // Throws std::invalid_argument if n is not a power of two or the order has too few levels.
  BinarySwapSchedule(Splitting splitting, int width, int height, int n, VisibilityOrder order);

  int stages() const { return rounds(); }
  Splitting splitting() const { return splitting_; }
  // stage in [1, stages()]
  StageStep step(int rank, int stage) const;
  Round round(int rank, int k) const override; // one send, one receive: the partner

private:
  Splitting splitting_;
};

} // namespace sortlast
