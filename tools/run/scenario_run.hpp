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

// A scenario's results: the machine it ran on and one aggregate per (method, n).
struct ScenarioResults {
  std::string scenario; // its file
  MachineSpec machine;
  // the run's engine settings that the machine document names beside the machine
  bool crosstraffic = true;
  sim::EnginePrecision precision;
  int processors_per_node = 1;
  std::vector<CaseResult> cases; // per n, per method: the scenario's order
  double wall_s = 0;
};
// The results file: {"scenario", "code_version", "machine", "cases": [...], "wall_s"}.
nlohmann::json to_json(const ScenarioResults& results);

ScenarioResults run_scenario(const Scenario& scenario, const RunOptions& options);

} // namespace sortlast::app
