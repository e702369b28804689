#pragma once
// Where an actor's work comes from: live kernels on real pixels (which also record the work
// trace), or a recorded trace replayed without touching a pixel. Actors do not know which.
#include "compositor.hpp"
#include "inprocess.hpp"

#include <memory>

namespace sortlast::sim {

// What one processor sends at one stage. The message content (live mode) travels by pointer;
// the network only sees the byte counts.
struct PackedStage {
  std::uint64_t header_bytes = 0;
  std::uint64_t payload_bytes = 0;
  WorkCounters counters;
  std::shared_ptr<const Message> message; // null when replaying
};

class WorkSource {
public:
  virtual ~WorkSource() = default;
  virtual PackedStage pack(int stage) = 0;
  virtual WorkCounters absorb(int stage, const PackedStage& received) = 0;
};

// Runs the kernels of one ProcessorCompositor and records what they did.
class LiveWork final : public WorkSource {
public:
  LiveWork(ProcessorCompositor& compositor, ProcessorTrace& trace)
      : c_(compositor), trace_(trace) {}
  PackedStage pack(int stage) override;
  WorkCounters absorb(int stage, const PackedStage& received) override;

private:
  ProcessorCompositor& c_;
  ProcessorTrace& trace_;
};

// Replays one processor's recorded trace.
class ReplayWork final : public WorkSource {
public:
  explicit ReplayWork(const ProcessorTrace& trace) : trace_(trace) {}
  PackedStage pack(int stage) override;
  WorkCounters absorb(int stage, const PackedStage& received) override;

private:
  const ProcessorTrace& trace_;
};

} // namespace sortlast::sim
