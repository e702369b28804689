#include "sim/model/round_driver.hpp"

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

void check_sends(int rank, int k, const Round& round, const PackedRound& packed) {
  if (packed.messages.size() != round.sends.size())
    throw std::logic_error(fmt::format("processor {} round {}: {} messages for {} sends", rank, k,
                                       packed.messages.size(), round.sends.size()));
  for (std::size_t i = 0; i < round.sends.size(); ++i)
    if (packed.messages[i].to != round.sends[i].to)
      throw std::logic_error(
          fmt::format("processor {} round {}: message {} goes to {}, the schedule "
                      "sends it to {}",
                      rank, k, i, packed.messages[i].to, round.sends[i].to));
}

StageTiming round_timing(const RoundReadings& r, double origin, bool first_round, double& end) {
  // a clock reading that ends an interval begun at `begin`: never earlier (a simulator's clock
  // never goes back; a real one read before the time zero is held at it)
  auto reading = [](double clock, double begin) { return std::max(clock, begin); };
  // a phase as the transport saw it, begun where the previous interval ended
  auto from = [](PhaseTimes p, double begin) {
    p.begin = begin;
    p.start = std::max(p.start, p.begin);
    p.finish = std::max(p.finish, p.start);
    return p;
  };
  StageTiming t;
  t.bytes_sent = r.bytes_sent;
  // every interval begins where the previous one ended, so a processor's intervals tile
  // [origin, end] and its parts sum to its end: on a simulator no time passes between them;
  // on a real machine the bookkeeping between phases (encoding a header, sorting what came)
  // is counted in the phase that follows
  const double copy_begin = r.begin;
  t.start = copy_begin - origin;
  if (first_round && copy_begin > origin) {
    // a real rank that started after the common time zero (the broadcast reaching it) waited
    t.syn += copy_begin - origin;
    t.intervals.push_back({Phase::Wait, 0.0, t.start});
    t.start = 0.0;
  }
  const double copy_end = reading(r.after_pack, copy_begin);
  t.cpy = copy_end - copy_begin;
  // interval ends are all (clock - origin): consecutive intervals share their ends exactly
  t.intervals.push_back({Phase::Copy, copy_begin - origin, copy_end - origin});
  const PhaseTimes head = from(r.head, copy_end);
  double last = reading(r.after_head, head.begin);
  close_phase(t, head, last, origin);
  if (r.data) {
    const PhaseTimes data = from(r.data_phase, last);
    last = reading(r.after_data, data.begin);
    close_phase(t, data, last, origin);
  }
  const double absorb_end = reading(r.after_absorb, last);
  t.cal = absorb_end - last;
  t.intervals.push_back({Phase::Composite, last - origin, absorb_end - origin});
  end = absorb_end;
  return t;
}

std::vector<const PackedStage*>
in_schedule_order(int rank, int k, const Round& round,
                  std::vector<std::unique_ptr<PackedStage>>& theirs) {
  std::sort(theirs.begin(), theirs.end(),
            [](const auto& a, const auto& b) { return a->from < b->from; });
  std::vector<std::size_t> where;
  for (const Receive& rc : round.receives) {
    const auto it = std::lower_bound(theirs.begin(), theirs.end(), rc.from,
                                     [](const auto& s, int from) { return s->from < from; });
    if (it == theirs.end() || (*it)->from != rc.from)
      throw std::logic_error(
          fmt::format("processor {} round {}: no message from {}", rank, k, rc.from));
    where.push_back(static_cast<std::size_t>(it - theirs.begin()));
  }
  std::vector<std::unique_ptr<PackedStage>> in_order;
  in_order.reserve(where.size());
  for (std::size_t i : where)
    in_order.push_back(std::move(theirs[i]));
  theirs = std::move(in_order);
  std::vector<const PackedStage*> ordered;
  ordered.reserve(theirs.size());
  for (const auto& m : theirs)
    ordered.push_back(m.get());
  return ordered;
}

void run_rounds(int rank, const Schedule& schedule, WorkSource& work, const CostModel& costs,
                Transport& tr, ActorTimeline& timeline) {
  const double origin = tr.origin();
  // where the last interval ended: never before the time zero (on a real machine a rank's
  // clock, aligned to rank 0's within the offset estimate's error, may read a little earlier)
  double mark = std::max(tr.clock(), origin);
  for (int k = 1; k <= schedule.rounds(); ++k) {
    const Round round = schedule.round(rank, k);
    RoundReadings r;
    r.begin = mark;
    // the work, then its modelled cost: a simulator charges the cost (the kernels take no
    // simulated time), a real machine has just spent the work's real time (compute is free)
    PackedRound mine = work.pack(k);
    tr.compute(costs.pack_seconds(mine.counters));
    r.after_pack = tr.clock();
    check_sends(rank, k, round, mine);

    // header exchange: sizes and geometry, every direction at once
    PayloadList payloads; // (to, bytes) of what I send
    for (const PackedStage& m : mine.messages) {
      r.bytes_sent += m.header_bytes + m.payload_bytes;
      payloads.emplace_back(m.to, m.payload_bytes);
    }
    std::vector<std::unique_ptr<PackedStage>> theirs;
    r.head = tr.exchange_headers(k, round, mine.messages, theirs);
    r.after_head = tr.clock();

    // headers arrive in any order: the data phase (its receives, its clear-to-sends) and the
    // composite go in the schedule's, so no result hangs on which of two simultaneous
    // arrivals an engine delivered first
    const std::vector<const PackedStage*> ordered = in_schedule_order(rank, k, round, theirs);
    // data exchange: only the messages that carry something
    r.data = tr.exchange_payloads(k, payloads, theirs, r.data_phase);
    if (r.data) r.after_data = tr.clock();

    tr.compute(costs.absorb_seconds(work.absorb(k, ordered)));
    r.after_absorb = tr.clock();
    timeline.stages.push_back(round_timing(r, origin, k == 1, mark));
  }
  timeline.end = mark - origin;
}

} // namespace sortlast::sim
