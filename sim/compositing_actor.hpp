#pragma once
// One processor of a compositing schedule as a SimGrid actor. Per round, as an MPI code with
// nonblocking sends and receives would: pack (charged compute), exchange the small headers
// with every peer of the round (all posted together), exchange the data (each side posts only
// the non-empty messages, known from the headers), composite in the schedule's order (charged
// compute). Binary swap has one peer per round (MPI_Sendrecv). The platform's protocol and the
// host's noise (system_model.hpp) shape when each message flows and how long each step takes.
#include "cost_model.hpp"
#include "schedule.hpp"
#include "system_model.hpp"
#include "timeline.hpp"
#include "work_source.hpp"

#include <memory>
#include <simgrid/s4u/Mailbox.hpp>
#include <vector>

namespace sortlast::sim {

class CompositingActor {
public:
  CompositingActor(int rank, const Schedule& schedule, WorkSource& work, const CostModel& costs,
                   double host_speed, double origin, const ProtocolSpec& protocol, HostNoise& noise,
                   ActorTimeline& timeline)
      : rank_(rank), schedule_(schedule), work_(work), costs_(costs), speed_(host_speed),
        origin_(origin), protocol_(protocol), noise_(noise), timeline_(timeline) {}
  void operator()();

  // The mailboxes a processor receives on in one round, one per kind of message: messages of
  // different rounds or kinds never match by mistake.
  static constexpr const char* kMailboxKinds[] = {"head", "data", "cts"};
  static simgrid::s4u::Mailbox* mailbox(const char* kind, int receiver, int round);

private:
  // Charges `seconds` of CPU on this actor's core (stretched by the host's noise); returns the
  // simulated time it took.
  double compute(double seconds) const;
  // The CPU cost of posting one message (protocol overhead, message jitter); returns the time.
  double post_overhead() const;
  // One exchange phase (headers, or data): its wait and transfer from `begin` to now.
  void close_phase(StageTiming& t, double begin, double start, double finish,
                   double overhead) const;
  // The data exchange of round k: `out` (to, bytes) of what this processor sends, `in` the
  // headers it received.
  void exchange_data(int k, const std::vector<std::pair<int, std::uint64_t>>& out,
                     const std::vector<std::unique_ptr<PackedStage>>& in, StageTiming& t) const;

  int rank_;
  const Schedule& schedule_;
  WorkSource& work_;
  const CostModel& costs_;
  double speed_;
  double origin_; // the case's time zero on the engine's clock: timelines are relative to it
  const ProtocolSpec& protocol_;
  HostNoise& noise_;
  ActorTimeline& timeline_;
};

} // namespace sortlast::sim
