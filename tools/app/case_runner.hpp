#pragma once
// One simulated case: one view of the scene, n processors, one method, on the scenario's
// machine. Runs in a process of its own (SimGrid cannot reset its engine).
#include "cost_model.hpp"
#include "platform.hpp"
#include "scenario.hpp"
#include "scene.hpp"
#include "timeline.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace sortlast::app {

struct CaseSpec {
  std::string method;
  int n = 1;
  int view = 0;
};

// Settings a command may change without editing the scenario (passed on to child processes).
struct RunOverrides {
  std::string model;    // empty: the scenario's
  std::string platform; // empty: the scenario's
  std::string costs;    // empty: the scenario's, else the platform's calibration
};

// The machine a case runs on, resolved from scenario and overrides.
struct MachineSpec {
  sim::PlatformSpec platform;
  sim::Calibration calibration;
  std::string model;
};
MachineSpec resolve_machine(const Scenario& scenario, const RunOverrides& overrides);

// The work trace of a case: its key (subimage cache key + method) and file in the cache.
std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec);
std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec);

// Per-processor breakdown (ms), per-stage bytes sent per processor, and the trace's pixel
// measurements, as JSON; `wall_s` is the only wall-clock field.
nlohmann::json run_case(const Scenario& scenario, const CaseSpec& spec,
                        const RunOverrides& overrides, const CacheOptions& cache);

} // namespace sortlast::app
