#pragma once
// What the round driver (round_driver.hpp) needs from whatever moves the messages: a clock,
// compute, and the round's two exchange phases. SimGrid actors (s4u_transport.hpp) and MPI
// ranks (mpi/mpi_transport.hpp) implement it; every line of method code above it is shared.
// No SimGrid and no MPI here.
#include "compositing/schedule.hpp"
#include "sim/model/work_source.hpp"

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace sortlast::sim {

// One exchange phase as the transport saw it, in the transport's clock: posted at `begin`; the
// transfers ran from `start` (the latest to start, no earlier than begin) to `finish` (the
// latest to end); `overhead` seconds of CPU went into posting and receiving.
struct PhaseTimes {
  double begin = 0, start = 0, finish = 0, overhead = 0;
};

// What a processor sends in the data phase: (to, payload bytes), empty payloads included.
using PayloadList = std::vector<std::pair<int, std::uint64_t>>;

class Transport {
public:
  virtual ~Transport() = default;
  // The transport's clock (seconds) and the case's time zero on it.
  virtual double clock() const = 0;
  virtual double origin() const = 0;
  // Accounts `seconds` of modelled CPU work: a simulator advances its clock, a real machine
  // does nothing (the work has just taken its real time). Returns the time it took.
  virtual double compute(double seconds) = 0;
  // Header phase of round k: every message's header goes to its receiver (and the message
  // with it: from here on it is the transport's), one header comes from every receive of the
  // round, in any order.
  virtual PhaseTimes exchange_headers(int k, const Round& round, std::vector<PackedStage>& sent,
                                      std::vector<std::unique_ptr<PackedStage>>& received) = 0;
  // Data phase of round k: the non-empty payloads of `sent` go out, those announced by
  // `received`'s headers come in (and complete their messages). False: nothing to exchange.
  virtual bool exchange_payloads(int k, const PayloadList& sent,
                                 std::vector<std::unique_ptr<PackedStage>>& received,
                                 PhaseTimes& times) = 0;
};

} // namespace sortlast::sim
