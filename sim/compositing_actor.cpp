#include "compositing_actor.hpp"

#include <fmt/format.h>
#include <simgrid/s4u.hpp>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

namespace {
// One mailbox per (kind, receiver, stage): messages of different stages never match by mistake.
sg4::Mailbox* mailbox(const char* kind, int receiver, int stage) {
  return sg4::Mailbox::by_name(fmt::format("{}-{}-{}", kind, receiver, stage));
}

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
  sent_.reserve(static_cast<std::size_t>(schedule_.stages()));
  for (int k = 1; k <= schedule_.stages(); ++k) {
    const StageStep step = schedule_.step(rank_, k);
    StageTiming t;
    t.partner = step.partner;
    t.start = sg4::Engine::get_clock() - origin_;

    sent_.push_back(work_.pack(k));
    const PackedStage& mine = sent_.back();
    t.cpy = compute(costs_.pack_seconds(mine.counters));
    t.bytes_sent = mine.header_bytes + mine.payload_bytes;

    // header exchange: sizes and geometry, both directions at once
    PackedStage* theirs = nullptr;
    double posted = sg4::Engine::get_clock();
    std::vector<sg4::CommPtr> header{
        mailbox("head", step.partner, k)
            ->put_async(const_cast<PackedStage*>(&mine), mine.header_bytes),
        mailbox("head", rank_, k)->get_async<PackedStage>(&theirs)};
    auto [start, finish] = wait_all(header);
    t.syn += start - posted;
    t.com += finish - start;

    // data exchange: only the directions that carry something
    std::vector<sg4::CommPtr> data;
    posted = sg4::Engine::get_clock();
    if (mine.payload_bytes > 0)
      data.push_back(mailbox("data", step.partner, k)
                         ->put_async(const_cast<PackedStage*>(&mine), mine.payload_bytes));
    PackedStage* payload_owner = nullptr;
    if (theirs->payload_bytes > 0)
      data.push_back(mailbox("data", rank_, k)->get_async<PackedStage>(&payload_owner));
    if (!data.empty()) {
      std::tie(start, finish) = wait_all(data);
      t.syn += start - posted;
      t.com += finish - start;
    }

    t.cal = compute(costs_.absorb_seconds(work_.absorb(k, *theirs)));
    timeline_.stages.push_back(t);
  }
  timeline_.end = sg4::Engine::get_clock() - origin_;
}

} // namespace sortlast::sim
