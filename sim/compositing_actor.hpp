#pragma once
// One processor of a compositing schedule as a SimGrid actor. Per round, as an MPI code with
// nonblocking sends and receives would: pack (charged compute), exchange the small headers
// with every peer of the round (all posted together), exchange the data (each side posts only
// the non-empty messages, known from the headers), composite in the schedule's order (charged
// compute). Binary swap has one peer per round (MPI_Sendrecv).
#include "cost_model.hpp"
#include "schedule.hpp"
#include "timeline.hpp"
#include "work_source.hpp"

#include <vector>

namespace sortlast::sim {

class CompositingActor {
public:
  CompositingActor(int rank, const Schedule& schedule, WorkSource& work, const CostModel& costs,
                   double host_speed, double origin, ActorTimeline& timeline)
      : rank_(rank), schedule_(schedule), work_(work), costs_(costs), speed_(host_speed),
        origin_(origin), timeline_(timeline) {}
  void operator()();

private:
  // Charges `seconds` of CPU on this actor's core; returns the simulated time it took.
  double compute(double seconds) const;

  int rank_;
  const Schedule& schedule_;
  WorkSource& work_;
  const CostModel& costs_;
  double speed_;
  double origin_; // the case's time zero on the engine's clock: timelines are relative to it
  ActorTimeline& timeline_;
};

} // namespace sortlast::sim
