#include "round_driver.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

void close_phase(StageTiming& t, const PhaseTimes& p, double end, double origin) {
  double syn = p.start - p.begin, com = p.finish - p.start;
  if (p.overhead > 0 || end != p.finish) {
    // the CPU time of posting and receiving counts as transfer, on top of the span of the
    // transfers themselves (overhead spent while other messages of the phase are in flight is
    // counted in both, capped by the phase); the rest of the phase the processor waited (for a
    // partner, a clear-to-send, data still in flight, or a post held up by jitter)
    com = std::min(end - p.begin, (p.finish - p.start) + p.overhead);
    syn = (end - p.begin) - com;
  }
  t.syn += syn;
  t.com += com;
  t.intervals.push_back({Phase::Wait, p.begin - origin, p.begin + syn - origin});
  t.intervals.push_back({Phase::Transfer, p.begin + syn - origin, end - origin});
}

void run_rounds(int rank, const Schedule& schedule, WorkSource& work, const CostModel& costs,
                Transport& tr, ActorTimeline& timeline) {
  const double origin = tr.origin();
  for (int k = 1; k <= schedule.rounds(); ++k) {
    const Round round = schedule.round(rank, k);
    StageTiming t;
    const double copy_begin = tr.clock();
    t.start = copy_begin - origin;

    // the work, then its modelled cost: a simulator charges the cost (the kernels take no
    // simulated time), a real machine has just spent the work's real time (compute is free)
    PackedRound mine = work.pack(k);
    tr.compute(costs.pack_seconds(mine.counters));
    const double copy_end = tr.clock();
    t.cpy = copy_end - copy_begin;
    // interval ends are all (clock - origin): consecutive intervals share their ends exactly
    t.intervals.push_back({Phase::Copy, t.start, copy_end - origin});
    if (mine.messages.size() != round.sends.size())
      throw std::logic_error(fmt::format("processor {} round {}: {} messages for {} sends", rank, k,
                                         mine.messages.size(), round.sends.size()));

    // header exchange: sizes and geometry, every direction at once
    PayloadList payloads; // (to, bytes) of what I send
    for (const PackedStage& m : mine.messages) {
      t.bytes_sent += m.header_bytes + m.payload_bytes;
      payloads.emplace_back(m.to, m.payload_bytes);
    }
    std::vector<std::unique_ptr<PackedStage>> theirs;
    const PhaseTimes head = tr.exchange_headers(k, round, mine.messages, theirs);
    close_phase(t, head, tr.clock(), origin);

    // data exchange: only the messages that carry something
    PhaseTimes data;
    if (tr.exchange_payloads(k, payloads, theirs, data)) close_phase(t, data, tr.clock(), origin);

    // headers arrive in any order: composite in the schedule's
    std::sort(theirs.begin(), theirs.end(),
              [](const auto& a, const auto& b) { return a->from < b->from; });
    std::vector<const PackedStage*> ordered;
    for (const Receive& rc : round.receives) {
      const auto it = std::lower_bound(theirs.begin(), theirs.end(), rc.from,
                                       [](const auto& s, int from) { return s->from < from; });
      if (it == theirs.end() || (*it)->from != rc.from)
        throw std::logic_error(
            fmt::format("processor {} round {}: no message from {}", rank, k, rc.from));
      ordered.push_back(it->get());
    }
    const double absorb_begin = tr.clock(), absorb_start = absorb_begin - origin;
    tr.compute(costs.absorb_seconds(work.absorb(k, ordered)));
    const double absorb_end = tr.clock();
    t.cal = absorb_end - absorb_begin;
    t.intervals.push_back({Phase::Composite, absorb_start, absorb_end - origin});
    timeline.stages.push_back(t);
  }
  timeline.end = tr.clock() - origin;
}

} // namespace sortlast::sim
