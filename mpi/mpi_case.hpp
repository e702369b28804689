#pragma once
// One case (a method, a view, n = the communicator's size) run by real MPI ranks: each rank
// takes its subimage from the scene cache, runs the method through the shared round driver on
// the MPI transport, and rank 0 gathers the breakdown, the work trace and the final image.
#include "tools/study/case_setup.hpp"

#include <mpi.h>
#include <nlohmann/json.hpp>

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

// Collective over `comm`. Returns, on rank 0, the case document (kCaseSchema) with
//   "platform": "mpi", "wire_bytes_sent_total" (what the ranks handed to MPI_Isend), and
//   "trace_matches_simulator": true | false | null (no trace cached for the case), with
//   "trace_mismatch" saying where when false: the gathered work trace (every counter and
//   message size) and image error against the simulator's cached trace for the same case.
// Other ranks return null.
nlohmann::json run_mpi_case(MPI_Comm comm, const Scenario& scenario, SceneRenderer& renderer,
                            const CaseSpec& spec, const MpiCaseOptions& options);

} // namespace sortlast::mpi
