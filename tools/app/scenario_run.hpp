#pragma once
// Runs every case of a scenario: renders what is not cached (once, here), then simulates each
// (method, n, view) in a child process, and aggregates views into the results document.
#include "case_runner.hpp"

#include <nlohmann/json.hpp>

namespace sortlast::app {

struct RunOptions {
  RunOverrides overrides;
  CacheOptions cache;
  int jobs = 2;
  bool quiet = false;
  std::vector<std::string> methods; // empty: the scenario's
  bool per_process = false;         // run each case as `sortlast case` (the path before fork_pool)
};

// The results document: {"scenario", "code_version", "machine", "cases": [...], "wall_s"}.
nlohmann::json run_scenario(const Scenario& scenario, const RunOptions& options);

// Aggregates one (method, n)'s per-view case documents (read_case_result's; means over
// processors and views). The results' per-round byte statistics keep their name "stages".
nlohmann::json aggregate_case(const Scenario& scenario, const MachineSpec& machine,
                              const std::vector<nlohmann::json>& views);

} // namespace sortlast::app
