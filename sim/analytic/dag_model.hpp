#pragma once
// The compositing run as a task graph (Boost.Graph): per processor and round a pack, an exchange
// and an absorb vertex; edges for the processor's own order and, for each exchange, from the
// pack of every peer of the round. Weights come from the work trace and the contention-free
// exchange_seconds() (network_bound.hpp). The longest path gives T_all; per-processor slack gives
// T_syn and T_fin. With one peer a round (binary swap) it equals SimGrid's CM02 when no two
// transfers share a link at once, and is a lower bound otherwise (e.g. with network/crosstraffic,
// whose acknowledgements share the reverse links). With several peers a round (direct send,
// radix-k, 2-3 swap, tree) it is an estimate: it serialises the round's bytes on the NIC after the
// last peer is ready, where SimGrid starts the flows of early peers at once; tests measure 0.90 to
// 1.006 times CM02 (tests/sim/test_sim_schedules.cpp).
// It models neither the platform's MPI protocol (per-message overhead, eager / rendezvous) nor
// its system noise (sim/model/system_model.hpp): it is the ideal-protocol, noise-free bound, and is
// compared with SimGrid under that protocol.
#include "compositing/inprocess.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/timeline.hpp"

#include <string>
#include <vector>

namespace sortlast::sim {

struct CriticalStep {
  int rank, stage;
  std::string phase; // pack | exchange | absorb
  double start, end;
};

struct DagResult {
  std::vector<Breakdown> per_processor; // seconds
  double t_all = 0;
  std::vector<CriticalStep> critical_path; // first to last
};

DagResult dag_model(const std::vector<ProcessorTrace>& trace, const PlatformSpec& platform,
                    int processors_per_node, const CostModel& costs);

} // namespace sortlast::sim
