#pragma once
// What a case is, independent of the engine that runs it: its spec, the machine it names, its
// schedule, its work trace's key and file, and its case document (the simulator and the MPI
// backend write the same one, case_result.hpp). No SimGrid here.
#include "compositing/method.hpp"
#include "compositing/schedule.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/replay_engine.hpp"
#include "sim/model/timeline.hpp"
#include "tools/study/case_result.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"
#include "tools/study/trace_io.hpp"

#include <memory>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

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
  std::string noise;    // empty: the scenario's; "on" | "off"
  int seeds = 0;        // 0: the scenario's
  std::string paje;     // non-empty: write SimGrid's Paje trace of the case there
  // the engine: empty for activities (actors when a Paje trace is asked), "actors", "activities"
  std::string replay;
  // where the network's latency and bandwidth come from: empty for the scenario's
  // run.network_values; "fitted" (the calibration's fitted network, on the platform it was
  // fitted on) or "datasheet" (the platform file's). See network_values_rule in case_setup.cpp.
  std::string network_values;
  bool platform_whatif = false; // a sweep over platforms: a what-if, like --platform
  // A sweep point's machine values (sweep_file.hpp; forked cases only, never passed to a
  // `sortlast case` process): keys of the platform file's tables, and cost constants by name.
  // They win over the calibration's network override.
  std::shared_ptr<const toml::table> platform_patch;
  std::vector<std::pair<std::string, double>> cost_values;
};

// The machine a case runs on, resolved from scenario and overrides.
struct MachineSpec {
  sim::PlatformSpec platform;
  sim::Calibration calibration;
  std::string model;
  bool noise = false;
  int seeds = 1;    // noise draws per case (1 when noise is off: every draw would be the same)
  std::string paje; // SimGrid's Paje trace file (empty: none)
  sim::ReplayEngine replay = sim::ReplayEngine::Activities; // the engine, live and replayed
  // Where the effective network values come from, for the machine line and the results:
  // "datasheet (FILE)", "fitted (CALIBRATION)" or "sweep point".
  std::string network_values; // the rule applied: "fitted" or "datasheet"
  std::string bandwidth_source, latency_source;
  double datasheet_bandwidth_Bps = 0, datasheet_latency_s = 0; // the platform file's values
  // One line each: a calibration fitted on another platform, a fitted network not used.
  std::vector<std::string> warnings;
};
// The machine in one line: platform, topology, effective network and its sources, the cost
// file and its compute host, model, protocol and noise ("machine: myrinet2000 ...").
std::string machine_line(const MachineSpec& machine);
MachineSpec resolve_machine(const Scenario& scenario, const RunOverrides& overrides);
// Throws std::invalid_argument (one line naming the platform and its file) when n processors,
// processors_per_node a node, need more nodes or cores than the machine has: checked before
// anything is rendered or forked.
void check_fits(const MachineSpec& machine, int n, int processors_per_node);

// The schedule of a case, for the view's order on the schedule's tree; an n the schedule does
// not allow is a std::invalid_argument naming the method and n.
std::unique_ptr<Schedule> case_schedule(const Scenario& scenario, SceneRenderer& renderer,
                                        const Method& method, const CaseSpec& spec);

// The work trace of a case: its key (subimage cache key + method) and file in the cache.
std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec);
std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec);
std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec, const CompositingTree& tree);
std::string trace_file_for(const CacheOptions& cache, const std::string& key);
// Whether every case of a view that renders on `shape` (those of `methods` at n whose schedule
// tree has that shape) has an intact work trace in the cache: such a view is replayed without a
// pixel, so it need not be rendered nor even read.
bool view_traced(SceneRenderer& renderer, const CacheOptions& cache,
                 const std::vector<std::string>& methods, int n, int view,
                 const std::string& shape);

// A breakdown (seconds) in milliseconds.
BreakdownMs in_ms(const sim::Breakdown& b);

// The case document from its parts, for every engine (the simulator, the dag rung, MPI): per
// seed every processor's breakdown (seconds), per round the bytes each processor sent, and the
// trace (its counters, image error and coverage).
CaseDocument case_document(const CaseSpec& spec,
                           const std::vector<std::vector<sim::Breakdown>>& seeds,
                           const std::vector<std::vector<std::uint64_t>>& bytes_per_round,
                           const CaseTrace& trace, bool replayed, double wall_s);

// Aggregates one (method, n)'s per-view case documents (means over processors and views).
CaseResult aggregate_case(const Scenario& scenario, const MachineSpec& machine,
                          const std::vector<CaseDocument>& views);

} // namespace sortlast::app
