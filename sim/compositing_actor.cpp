#include "compositing_actor.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <memory>
#include <simgrid/s4u.hpp>
#include <stdexcept>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

namespace {
// What a size-only transfer carries: the address of this marker (nothing reads or writes it).
char size_only_marker = 0;

// Waits for the comms and returns (latest start, latest finish) of the transfers, no earlier
// than `posted` (an eager message may have flowed before its receive was posted).
std::pair<double, double> wait_all(std::vector<sg4::CommPtr>& comms, double posted) {
  double start = posted, finish = posted;
  for (sg4::CommPtr& c : comms)
    c->wait();
  for (const sg4::CommPtr& c : comms) {
    start = std::max(start, c->get_start_time());
    finish = std::max(finish, c->get_finish_time());
  }
  return {start, finish};
}
} // namespace

sg4::Mailbox* CompositingActor::mailbox(const char* kind, int receiver, int round) {
  return sg4::Mailbox::by_name(fmt::format("{}-{}-{}", kind, receiver, round));
}

double CompositingActor::compute(double seconds) const {
  const double t0 = sg4::Engine::get_clock();
  if (seconds > 0) sg4::this_actor::execute(noise_.compute_span(t0 - origin_, seconds) * speed_);
  return sg4::Engine::get_clock() - t0;
}

double CompositingActor::post_overhead() const {
  // the post is late by the message jitter (the processor is held up, not computing: it counts
  // as waiting), then the library spends its CPU overhead (counted as transfer)
  if (const double d = noise_.message_delay(); d > 0) sg4::this_actor::sleep_for(d);
  return compute(protocol_.overhead_s);
}

void CompositingActor::close_phase(StageTiming& t, double begin, double start, double finish,
                                   double overhead) const {
  const double end = sg4::Engine::get_clock();
  double syn = start - begin, com = finish - start;
  if (overhead > 0 || end != finish) {
    // the CPU time of posting and receiving counts as transfer, on top of the span of the
    // transfers themselves (overhead spent while other messages of the phase are in flight is
    // counted in both, capped by the phase); the rest of the phase the processor waited (for a
    // partner, a clear-to-send, data still in flight, or a post held up by jitter)
    com = std::min(end - begin, (finish - start) + overhead);
    syn = (end - begin) - com;
  }
  t.syn += syn;
  t.com += com;
  t.intervals.push_back({Phase::Wait, begin - origin_, begin + syn - origin_});
  t.intervals.push_back({Phase::Transfer, begin + syn - origin_, end - origin_});
}

void CompositingActor::exchange_data(int k, const std::vector<std::pair<int, std::uint64_t>>& out,
                                     const std::vector<std::unique_ptr<PackedStage>>& in,
                                     StageTiming& t) const {
  const double begin = sg4::Engine::get_clock();
  double overhead = 0;
  std::vector<sg4::CommPtr> comms;
  auto rendezvous = [&](std::uint64_t bytes) {
    return !protocol_.ideal && !protocol_.eager(bytes);
  };
  std::size_t waiting_for_cts = 0;
  for (const auto& [to, bytes] : out) {
    if (bytes == 0) continue;
    if (rendezvous(bytes)) {
      ++waiting_for_cts;
      continue;
    }
    overhead += post_overhead();
    comms.push_back(mailbox("data", to, k)->put_async(&size_only_marker, bytes));
  }
  // a rendezvous message needs this side's clear-to-send (its header was the request)
  std::vector<void*> none(in.size(), nullptr);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::uint64_t bytes = in[i]->payload_bytes;
    if (bytes == 0) continue;
    if (rendezvous(bytes)) {
      overhead += post_overhead();
      comms.push_back(
          mailbox("cts", in[i]->from, k)->put_async(new int(rank_), protocol_.control_bytes));
    }
    comms.push_back(mailbox("data", rank_, k)->get_async(&none[i]));
  }
  if (waiting_for_cts > 0) {
    // each rendezvous message leaves when its receiver's clear-to-send arrives
    // a clear-to-send names its receiver: at most one message per peer and round (as every
    // schedule's rule gives), so the receiver identifies the message
    std::vector<std::uint64_t> bytes_to(static_cast<std::size_t>(schedule_.processors()), 0);
    for (const auto& [to, bytes] : out) {
      if (bytes_to[static_cast<std::size_t>(to)] != 0)
        throw std::logic_error(
            fmt::format("processor {} round {}: two messages to {}", rank_, k, to));
      bytes_to[static_cast<std::size_t>(to)] = bytes;
    }
    std::vector<int*> from(waiting_for_cts, nullptr);
    std::vector<sg4::CommPtr> pending;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < from.size(); ++i) {
      pending.push_back(mailbox("cts", rank_, k)->get_async<int>(&from[i]));
      index.push_back(i);
    }
    while (!pending.empty()) {
      const auto got = static_cast<std::size_t>(sg4::Comm::wait_any(pending));
      const std::unique_ptr<int> peer(from[index[got]]);
      pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(got));
      index.erase(index.begin() + static_cast<std::ptrdiff_t>(got));
      overhead += compute(protocol_.overhead_s); // receiving the clear-to-send
      overhead += post_overhead();
      comms.push_back(
          mailbox("data", *peer, k)
              ->put_async(&size_only_marker, bytes_to[static_cast<std::size_t>(*peer)]));
    }
  }
  if (comms.empty()) return;
  auto [start, finish] = wait_all(comms, begin);
  std::size_t received = 0;
  for (const auto& m : in)
    received += m->payload_bytes > 0 ? 1 : 0;
  overhead += compute(protocol_.overhead_s * double(received));
  close_phase(t, begin, start, finish, overhead);
}

void CompositingActor::operator()() {
  for (int k = 1; k <= schedule_.rounds(); ++k) {
    const Round round = schedule_.round(rank_, k);
    StageTiming t;
    t.start = sg4::Engine::get_clock() - origin_;

    PackedRound mine = work_.pack(k);
    t.cpy = compute(costs_.pack_seconds(mine.counters));
    // interval ends are all (clock - origin): consecutive intervals share their ends exactly
    t.intervals.push_back({Phase::Copy, t.start, sg4::Engine::get_clock() - origin_});
    if (mine.messages.size() != round.sends.size())
      throw std::logic_error(fmt::format("processor {} round {}: {} messages for {} sends", rank_,
                                         k, mine.messages.size(), round.sends.size()));

    // header exchange: sizes and geometry, every direction at once. Each packed message travels
    // with its header and belongs to the receiver from then on (the S4U way: a payload handed
    // over by owned pointer); the sender keeps only its sizes.
    std::vector<std::pair<int, std::uint64_t>> payloads; // (to, bytes) of what I send
    std::vector<PackedStage*> slots(round.receives.size(), nullptr);
    std::vector<sg4::CommPtr> header;
    const double posted = sg4::Engine::get_clock();
    double overhead = 0;
    for (PackedStage& m : mine.messages) {
      t.bytes_sent += m.header_bytes + m.payload_bytes;
      payloads.emplace_back(m.to, m.payload_bytes);
      const std::uint64_t bytes = m.header_bytes;
      const int to = m.to;
      overhead += post_overhead();
      header.push_back(mailbox("head", to, k)->put_async(new PackedStage(std::move(m)), bytes));
    }
    for (PackedStage*& slot : slots)
      header.push_back(mailbox("head", rank_, k)->get_async<PackedStage>(&slot));
    const auto [start, finish] = wait_all(header, posted);
    std::vector<std::unique_ptr<PackedStage>> theirs;
    theirs.reserve(slots.size());
    for (PackedStage* s : slots)
      theirs.emplace_back(s);
    overhead += compute(protocol_.overhead_s * double(slots.size()));
    close_phase(t, posted, start, finish, overhead);

    // data exchange: only the messages that carry something; the content came with the header,
    // so these transfers carry only their size (SimGrid refuses a null payload: they carry a
    // pointer to a marker nobody reads)
    exchange_data(k, payloads, theirs, t);

    // headers arrive in any order: composite in the schedule's
    std::sort(theirs.begin(), theirs.end(),
              [](const auto& a, const auto& b) { return a->from < b->from; });
    std::vector<const PackedStage*> ordered;
    for (const Receive& rc : round.receives) {
      const auto it = std::lower_bound(theirs.begin(), theirs.end(), rc.from,
                                       [](const auto& s, int from) { return s->from < from; });
      if (it == theirs.end() || (*it)->from != rc.from)
        throw std::logic_error(
            fmt::format("processor {} round {}: no message from {}", rank_, k, rc.from));
      ordered.push_back(it->get());
    }
    const double absorb_start = sg4::Engine::get_clock() - origin_;
    t.cal = compute(costs_.absorb_seconds(work_.absorb(k, ordered)));
    t.intervals.push_back({Phase::Composite, absorb_start, sg4::Engine::get_clock() - origin_});
    timeline_.stages.push_back(t);
  }
  timeline_.end = sg4::Engine::get_clock() - origin_;
}

} // namespace sortlast::sim
