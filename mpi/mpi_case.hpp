#pragma once
// One case (a method, a view, n = the communicator's size) run by real MPI ranks: each rank
// takes its subimage from the scene cache, runs the method through the shared round driver on
// the MPI transport, and rank 0 gathers the breakdown, the work trace and the final image.
#include "tools/study/case_setup.hpp"

#include <cstdint>
#include <mpi.h>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace sortlast::mpi {

using app::CacheOptions;
using app::CaseSpec;
using app::CaseTrace;
using app::Scenario;
using app::SceneRenderer;

struct MpiCaseOptions {
  CacheOptions cache;
  double clock_offset = 0; // clock_offset_to_rank0's
  // SMPI: charge the work with these costs on a host of this speed (flops/s); 0: real machine
  sim::CostModel costs;
  double host_flops = 0;
};

// One case as rank 0 gathered it: the case document (case_result.hpp) and what the MPI run adds.
struct MpiCase {
  app::CaseDocument doc;
  std::string platform;                    // "mpi", or "smpi" under SimGrid's SMPI
  std::uint64_t wire_bytes_sent_total = 0; // what the ranks handed to MPI_Isend
  // the gathered work trace (every counter and message size) and image error against the
  // simulator's cached trace for the same case; nullopt: no trace cached for the case
  std::optional<bool> trace_matches_simulator;
  std::string trace_mismatch; // where, when it does not match
};
// The case document's keys, and "platform", "wire_bytes_sent_total",
// "trace_matches_simulator": true | false | null, "trace_mismatch" (when false).
nlohmann::json to_json(const MpiCase& c);

// Collective over `comm`. Returns the case on rank 0, nullopt on the other ranks.
std::optional<MpiCase> run_mpi_case(MPI_Comm comm, const Scenario& scenario,
                                    SceneRenderer& renderer, const CaseSpec& spec,
                                    const MpiCaseOptions& options);

} // namespace sortlast::mpi
