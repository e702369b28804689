#include "compositing_actor.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <memory>
#include <simgrid/s4u.hpp>
#include <stdexcept>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

namespace {
// One mailbox per (kind, receiver, round): messages of different rounds never match by mistake.
sg4::Mailbox* mailbox(const char* kind, int receiver, int round) {
  return sg4::Mailbox::by_name(fmt::format("{}-{}-{}", kind, receiver, round));
}

// What a size-only transfer carries: the address of this marker (nothing reads or writes it).
char size_only_marker = 0;

// Waits for the comms and returns (latest start, latest finish) of the transfers.
std::pair<double, double> wait_all(std::vector<sg4::CommPtr>& comms) {
  double start = sg4::Engine::get_clock(), finish = start;
  for (sg4::CommPtr& c : comms)
    c->wait();
  for (const sg4::CommPtr& c : comms) {
    start = std::max(start, c->get_start_time());
    finish = std::max(finish, c->get_finish_time());
  }
  return {start, finish};
}
} // namespace

double CompositingActor::compute(double seconds) const {
  const double t0 = sg4::Engine::get_clock();
  if (seconds > 0) sg4::this_actor::execute(seconds * speed_);
  return sg4::Engine::get_clock() - t0;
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
    double posted = sg4::Engine::get_clock();
    for (PackedStage& m : mine.messages) {
      t.bytes_sent += m.header_bytes + m.payload_bytes;
      payloads.emplace_back(m.to, m.payload_bytes);
      const std::uint64_t bytes = m.header_bytes;
      const int to = m.to;
      header.push_back(mailbox("head", to, k)->put_async(new PackedStage(std::move(m)), bytes));
    }
    for (PackedStage*& slot : slots)
      header.push_back(mailbox("head", rank_, k)->get_async<PackedStage>(&slot));
    auto [start, finish] = wait_all(header);
    std::vector<std::unique_ptr<PackedStage>> theirs;
    theirs.reserve(slots.size());
    for (PackedStage* s : slots)
      theirs.emplace_back(s);
    t.syn += start - posted;
    t.com += finish - start;
    t.intervals.push_back({Phase::Wait, posted - origin_, start - origin_});
    t.intervals.push_back({Phase::Transfer, start - origin_, finish - origin_});

    // data exchange: only the messages that carry something; the content came with the header,
    // so these transfers carry only their size (SimGrid refuses a null payload: they carry a
    // pointer to a marker nobody reads)
    std::vector<sg4::CommPtr> data;
    posted = sg4::Engine::get_clock();
    for (const auto& [to, bytes] : payloads)
      if (bytes > 0) data.push_back(mailbox("data", to, k)->put_async(&size_only_marker, bytes));
    std::vector<void*> none(theirs.size(), nullptr);
    for (std::size_t i = 0; i < theirs.size(); ++i)
      if (theirs[i]->payload_bytes > 0)
        data.push_back(mailbox("data", rank_, k)->get_async(&none[i]));
    if (!data.empty()) {
      std::tie(start, finish) = wait_all(data);
      t.syn += start - posted;
      t.com += finish - start;
      t.intervals.push_back({Phase::Wait, posted - origin_, start - origin_});
      t.intervals.push_back({Phase::Transfer, start - origin_, finish - origin_});
    }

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
