#include "sim/simgrid/s4u_transport.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <simgrid/s4u.hpp>
#include <stdexcept>
#include <tuple>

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
// Of the clear-to-sends that have arrived, the one to answer first: the earliest, ties to the
// lowest sender (no result hangs on which of two simultaneous arrivals the engine delivered
// first; the activity replay follows the same rule).
std::size_t first_arrived(std::vector<sg4::CommPtr>& pending, const std::vector<int*>& from,
                          const std::vector<std::size_t>& index) {
  std::size_t best = pending.size();
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (!pending[i]->test()) continue;
    if (best == pending.size()) {
      best = i;
      continue;
    }
    const double t = pending[i]->get_finish_time(), tb = pending[best]->get_finish_time();
    if (t < tb || (t == tb && *from[index[i]] < *from[index[best]])) best = i;
  }
  if (best == pending.size()) throw std::logic_error("wait_any returned with nothing arrived");
  return best;
}
} // namespace

sg4::Mailbox* S4uTransport::mailbox(const char* kind, int receiver, int round) {
  return sg4::Mailbox::by_name(fmt::format("{}-{}-{}", kind, receiver, round));
}

double S4uTransport::clock() const {
  return sg4::Engine::get_clock();
}

double S4uTransport::compute(double seconds) {
  const double t0 = sg4::Engine::get_clock();
  if (seconds > 0) sg4::this_actor::execute(noise_.compute_span(t0 - origin_, seconds) * speed_);
  return sg4::Engine::get_clock() - t0;
}

double S4uTransport::post_overhead() {
  // the post is late by the message jitter (the processor is held up, not computing: it counts
  // as waiting), then the library spends its CPU overhead (counted as transfer)
  if (const double d = noise_.message_delay(); d > 0) sg4::this_actor::sleep_for(d);
  return compute(protocol_.overhead_s);
}

PhaseTimes S4uTransport::exchange_headers(int k, const Round& round, std::vector<PackedStage>& sent,
                                          std::vector<std::unique_ptr<PackedStage>>& received) {
  // Each packed message travels with its header and belongs to the receiver from then on (the
  // S4U way: a payload handed over by owned pointer); the sender keeps only its sizes.
  std::vector<PackedStage*> slots(round.receives.size(), nullptr);
  std::vector<sg4::CommPtr> header;
  PhaseTimes p;
  p.begin = sg4::Engine::get_clock();
  for (PackedStage& m : sent) {
    const std::uint64_t bytes = m.header_bytes;
    const int to = m.to;
    p.overhead += post_overhead();
    header.push_back(mailbox("head", to, k)->put_async(new PackedStage(std::move(m)), bytes));
  }
  for (PackedStage*& slot : slots)
    header.push_back(mailbox("head", rank_, k)->get_async<PackedStage>(&slot));
  std::tie(p.start, p.finish) = wait_all(header, p.begin);
  received.clear();
  received.reserve(slots.size());
  for (PackedStage* s : slots)
    received.emplace_back(s);
  p.overhead += compute(protocol_.overhead_s * double(slots.size()));
  return p;
}

bool S4uTransport::exchange_payloads(int k, const PayloadList& out,
                                     std::vector<std::unique_ptr<PackedStage>>& in, PhaseTimes& p) {
  // the content came with the header, so these transfers carry only their size (SimGrid
  // refuses a null payload: they carry a pointer to a marker nobody reads)
  p = PhaseTimes{};
  p.begin = sg4::Engine::get_clock();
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
    p.overhead += post_overhead();
    comms.push_back(mailbox("data", to, k)->put_async(&size_only_marker, bytes));
  }
  // a rendezvous message needs this side's clear-to-send (its header was the request)
  std::vector<void*> none(in.size(), nullptr);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const std::uint64_t bytes = in[i]->payload_bytes;
    if (bytes == 0) continue;
    if (rendezvous(bytes)) {
      p.overhead += post_overhead();
      comms.push_back(
          mailbox("cts", in[i]->from, k)->put_async(new int(rank_), protocol_.control_bytes));
    }
    comms.push_back(mailbox("data", rank_, k)->get_async(&none[i]));
  }
  if (waiting_for_cts > 0) {
    // each rendezvous message leaves when its receiver's clear-to-send arrives
    // a clear-to-send names its receiver: at most one message per peer and round (as every
    // schedule's rule gives), so the receiver identifies the message
    std::vector<std::uint64_t> bytes_to(static_cast<std::size_t>(processors_), 0);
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
      sg4::Comm::wait_any(pending);
      const std::size_t got = first_arrived(pending, from, index);
      const std::unique_ptr<int> peer(from[index[got]]);
      pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(got));
      index.erase(index.begin() + static_cast<std::ptrdiff_t>(got));
      p.overhead += compute(protocol_.overhead_s); // receiving the clear-to-send
      p.overhead += post_overhead();
      comms.push_back(
          mailbox("data", *peer, k)
              ->put_async(&size_only_marker, bytes_to[static_cast<std::size_t>(*peer)]));
    }
  }
  if (comms.empty()) return false;
  std::tie(p.start, p.finish) = wait_all(comms, p.begin);
  std::size_t received = 0;
  for (const auto& m : in)
    received += m->payload_bytes > 0 ? 1 : 0;
  p.overhead += compute(protocol_.overhead_s * double(received));
  return true;
}

} // namespace sortlast::sim
