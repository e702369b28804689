#pragma once
// Where an actor's work comes from: live kernels on real pixels (which also record the work
// trace), or a recorded trace replayed without touching a pixel. Actors do not know which.
#include "compositing/compositor.hpp"
#include "compositing/inprocess.hpp"

#include <memory>
#include <vector>

namespace sortlast::sim {

// One message of a round. It travels with its header and belongs to the receiver from then on;
// the network only sees the byte counts. The content is null when replaying.
struct PackedStage {
  int from = 0, to = 0;
  std::uint64_t header_bytes = 0;
  std::uint64_t payload_bytes = 0;
  std::unique_ptr<const Message> message;
};

// What a processor sends in one round: its messages in the schedule's send order and the
// send-side work it took to pack them.
struct PackedRound {
  WorkCounters counters;
  std::vector<PackedStage> messages;
};

class WorkSource {
public:
  virtual ~WorkSource() = default;
  virtual PackedRound pack(int round) = 0;
  // `received`: the round's messages in the schedule's receive order.
  virtual WorkCounters absorb(int round, const std::vector<const PackedStage*>& received) = 0;
};

// Runs the kernels of one ProcessorCompositor and records what they did.
class LiveWork final : public WorkSource {
public:
  LiveWork(ProcessorCompositor& compositor, ProcessorTrace& trace)
      : c_(compositor), trace_(trace) {}
  PackedRound pack(int round) override;
  WorkCounters absorb(int round, const std::vector<const PackedStage*>& received) override;

private:
  ProcessorCompositor& c_;
  ProcessorTrace& trace_;
};

// Replays one processor's recorded trace.
class ReplayWork final : public WorkSource {
public:
  ReplayWork(const ProcessorTrace& trace, int rank) : trace_(trace), rank_(rank) {}
  PackedRound pack(int round) override;
  WorkCounters absorb(int round, const std::vector<const PackedStage*>& received) override;

private:
  const ProcessorTrace& trace_;
  int rank_;
};

} // namespace sortlast::sim
