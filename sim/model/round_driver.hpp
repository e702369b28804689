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

// The clock readings of one round as a transport gave them, before any clamping: where the
// round began (the end of the previous one) and the clock after packing, after each exchange
// phase (its trailing CPU overhead included) and after compositing. Engines that are not a
// sequential program (the activity replay) fill it from their activities' dates.
struct RoundReadings {
  double begin = 0, after_pack = 0;
  PhaseTimes head;
  double after_head = 0;
  bool data = false; // a data phase took place
  PhaseTimes data_phase;
  double after_data = 0, after_absorb = 0;
  std::uint64_t bytes_sent = 0;
};

// The round's timing from its readings, relative to `origin`: every interval begins where the
// previous one ended, so a processor's intervals tile [origin, end]. Returns it; `end` is set
// to where the round ended on the transport's clock (the next round's begin).
StageTiming round_timing(const RoundReadings& r, double origin, bool first_round, double& end);

// Throws unless `packed` holds one message per send of the round, in its order (both engines
// walk the schedule's sends and the packed messages as one list).
void check_sends(int rank, int k, const Round& round, const PackedRound& packed);

// Puts the round's received messages in the schedule's receive order and returns them; throws
// when one is missing.
std::vector<const PackedStage*>
in_schedule_order(int rank, int k, const Round& round,
                  std::vector<std::unique_ptr<PackedStage>>& theirs);

// Splits a closed phase into waiting and transfer, appends both intervals to `t` and adds them
// to its T_syn and T_com: the transfers' span plus the CPU overhead of the phase counts as
// transfer (capped by the phase), the rest of it the processor waited. `end` is the clock when
// the phase closed.
void close_phase(StageTiming& t, const PhaseTimes& p, double end, double origin);

} // namespace sortlast::sim
