#pragma once
// One simulated case: one view of the scene, n processors, one method, on the scenario's
// machine. Runs in a process of its own (SimGrid cannot reset its engine).
#include "compositing/method.hpp"
#include "compositing/schedule.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/timeline.hpp"
#include "sim/simgrid/simulation.hpp"
#include "tools/study/case_setup.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"
#include "tools/study/trace_io.hpp"

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

namespace sortlast::app {

// The engine's configuration for the scenario on a machine.
sim::SimulationConfig simulation_config(const Scenario& scenario, const MachineSpec& machine);

// Simulates one case (SimGrid: once per process) and returns its case document.
// One case simulated (live, or replaying its cached trace): every processor's timeline.
struct SimulatedCase {
  std::vector<sim::ActorTimeline> timelines;                // seed 1
  std::vector<std::vector<sim::ActorTimeline>> other_seeds; // seeds 2.. (noise on)
  CaseTrace trace;
  bool replayed = false;
  int rounds = 0;
};
SimulatedCase simulate_case(const Scenario& scenario, const CaseSpec& spec,
                            const RunOverrides& overrides, const CacheOptions& cache);

// What a case needs that does not depend on the machine, prepared once in a parent process and
// inherited by the forked child that simulates it (process_pool.hpp): the schedule for the view,
// the work trace's key and file, and the trace itself when the cache holds a valid one.
struct PreparedCase {
  CaseSpec spec;
  std::unique_ptr<Schedule> schedule;
  std::string key, trace_path;
  std::optional<CaseTrace> trace; // empty: the case runs live (and records it)
};
PreparedCase prepare_case(const Scenario& scenario, SceneRenderer& renderer, const CaseSpec& spec,
                          const CacheOptions& cache);
// Simulates a prepared case on a machine: replays its trace, or runs the kernels on the cached
// subimages and records the trace. simulate_case is prepare_case and this, in one process.
SimulatedCase simulate_prepared(const Scenario& scenario, const MachineSpec& machine,
                                const PreparedCase& prepared, SceneRenderer& renderer,
                                const CacheOptions& cache);
// The case document of a simulated case (case_result.hpp); wall_s is its only wall-clock field.
CaseDocument case_document(const CaseSpec& spec, const SimulatedCase& run, double wall_s);

CaseDocument run_case(const Scenario& scenario, const CaseSpec& spec, const RunOverrides& overrides,
                      const CacheOptions& cache);

} // namespace sortlast::app
