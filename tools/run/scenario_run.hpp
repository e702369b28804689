#pragma once
// Runs every case of a scenario: renders what is not cached (once, here), then simulates each
// (method, n, view) in a child process, and aggregates views into the results document.
#include "tools/run/case_runner.hpp"

#include <nlohmann/json.hpp>

namespace sortlast::app {

struct RunOptions {
  RunOverrides overrides;
  CacheOptions cache;
  int jobs = 2;
  bool quiet = false;
  std::vector<std::string> methods; // empty: the scenario's
  bool per_process = false;         // run each case as `sortlast case` (the path before fork_pool)
  // wall seconds one case's child may run before it is killed and the run fails naming the case
  // (0: no limit). The largest case measured, a live 1024-processor frame, takes about 5 s.
  double case_timeout_s = 1800;
};

// The results document: {"scenario", "code_version", "machine", "cases": [...], "wall_s"}.
nlohmann::json run_scenario(const Scenario& scenario, const RunOptions& options);

} // namespace sortlast::app
