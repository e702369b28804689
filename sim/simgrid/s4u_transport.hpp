#pragma once
// The round driver's transport on SimGrid: one actor per processor, messages through mailboxes.
// Compute is charged on the actor's core (stretched by the host's noise). The platform's MPI
// protocol is modelled here: each message pays the library's CPU overhead when posted and
// received, small ones flow eagerly, large ones wait for the receiver's clear-to-send.
#include "sim/model/system_model.hpp"
#include "sim/model/transport.hpp"

#include <simgrid/s4u/Mailbox.hpp>

namespace sortlast::sim {

class S4uTransport final : public Transport {
public:
  S4uTransport(int rank, int processors, double host_speed, double origin,
               const ProtocolSpec& protocol, HostNoise& noise)
      : rank_(rank), processors_(processors), speed_(host_speed), origin_(origin),
        protocol_(protocol), noise_(noise) {}

  // The mailboxes a processor receives on in one round, one per kind of message: messages of
  // different rounds or kinds never match by mistake.
  static constexpr const char* kMailboxKinds[] = {"head", "data", "cts"};
  static simgrid::s4u::Mailbox* mailbox(const char* kind, int receiver, int round);

  double clock() const override;
  double origin() const override { return origin_; }
  double compute(double seconds) override;
  PhaseTimes exchange_headers(int k, const Round& round, std::vector<PackedStage>& sent,
                              std::vector<std::unique_ptr<PackedStage>>& received) override;
  bool exchange_payloads(int k, const PayloadList& sent,
                         std::vector<std::unique_ptr<PackedStage>>& received,
                         PhaseTimes& times) override;

private:
  // The CPU cost of posting one message (protocol overhead, message jitter); returns the time.
  double post_overhead();

  int rank_;
  int processors_;
  double speed_;
  double origin_;
  const ProtocolSpec& protocol_;
  HostNoise& noise_;
};

} // namespace sortlast::sim
