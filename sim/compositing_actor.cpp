#include "compositing_actor.hpp"

#include <fmt/format.h>
#include <memory>
#include <simgrid/s4u.hpp>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

namespace {
// One mailbox per (kind, receiver, stage): messages of different stages never match by mistake.
sg4::Mailbox* mailbox(const char* kind, int receiver, int stage) {
  return sg4::Mailbox::by_name(fmt::format("{}-{}-{}", kind, receiver, stage));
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
  for (int k = 1; k <= schedule_.stages(); ++k) {
    const StageStep step = schedule_.step(rank_, k);
    StageTiming t;
    t.partner = step.partner;
    t.start = sg4::Engine::get_clock() - origin_;

    // The packed stage travels with the header and belongs to the receiver from then on (the
    // S4U way: a payload handed over by owned pointer); the sender keeps only its sizes.
    auto mine = std::make_unique<PackedStage>(work_.pack(k));
    const std::uint64_t header_bytes = mine->header_bytes, payload_bytes = mine->payload_bytes;
    t.cpy = compute(costs_.pack_seconds(mine->counters));
    t.bytes_sent = header_bytes + payload_bytes;

    // header exchange: sizes and geometry, both directions at once
    PackedStage* received = nullptr;
    double posted = sg4::Engine::get_clock();
    std::vector<sg4::CommPtr> header{
        mailbox("head", step.partner, k)->put_async(mine.release(), header_bytes),
        mailbox("head", rank_, k)->get_async<PackedStage>(&received)};
    auto [start, finish] = wait_all(header);
    const std::unique_ptr<PackedStage> theirs(received);
    t.syn += start - posted;
    t.com += finish - start;

    // data exchange: only the directions that carry something; the content came with the
    // header, so these transfers carry only their size (SimGrid refuses a null payload: they
    // carry a pointer to a marker nobody reads)
    std::vector<sg4::CommPtr> data;
    posted = sg4::Engine::get_clock();
    if (payload_bytes > 0)
      data.push_back(mailbox("data", step.partner, k)->put_async(&size_only_marker, payload_bytes));
    void* none = nullptr;
    if (theirs->payload_bytes > 0) data.push_back(mailbox("data", rank_, k)->get_async(&none));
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
