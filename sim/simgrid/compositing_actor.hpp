#pragma once
// One processor of a compositing schedule as a SimGrid actor: the shared round driver
// (round_driver.hpp) on the S4U transport (s4u_transport.hpp). The platform's protocol and the
// host's noise (system_model.hpp) shape when each message flows and how long each step takes.
#include "compositing/schedule.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/system_model.hpp"
#include "sim/model/timeline.hpp"
#include "sim/model/work_source.hpp"

namespace sortlast::sim {

class CompositingActor {
public:
  CompositingActor(int rank, const Schedule& schedule, WorkSource& work, const CostModel& costs,
                   double host_speed, double origin, const ProtocolSpec& protocol, HostNoise& noise,
                   ActorTimeline& timeline)
      : rank_(rank), schedule_(schedule), work_(work), costs_(costs), speed_(host_speed),
        origin_(origin), protocol_(protocol), noise_(noise), timeline_(timeline) {}
  void operator()();

private:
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
