#pragma once
// One processor of a compositing schedule, round by round, as an MPI code with nonblocking
// sends and receives would run it: pack (compute), exchange the small headers with every peer
// of the round (all posted together), exchange the data (only the non-empty messages, known
// from the headers), composite in the schedule's order (compute). The transport decides how
// messages travel and how compute is accounted; the timeline is measured the same way on all.
#include "compositing/schedule.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/timeline.hpp"
#include "sim/model/transport.hpp"
#include "sim/model/work_source.hpp"

namespace sortlast::sim {

// Runs every round of `schedule` for `rank` and fills its timeline (relative to the
// transport's origin).
void run_rounds(int rank, const Schedule& schedule, WorkSource& work, const CostModel& costs,
                Transport& transport, ActorTimeline& timeline);

// Splits a closed phase into waiting and transfer, appends both intervals to `t` and adds them
// to its T_syn and T_com: the transfers' span plus the CPU overhead of the phase counts as
// transfer (capped by the phase), the rest of it the processor waited. `end` is the clock when
// the phase closed.
void close_phase(StageTiming& t, const PhaseTimes& p, double end, double origin);

} // namespace sortlast::sim
