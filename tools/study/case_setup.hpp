#pragma once
// What a case is, independent of the engine that runs it: its spec, the machine it names, its
// schedule, its work trace's key and file, and its case document (the simulator and the MPI
// backend write the same one). No SimGrid here.
#include "compositing/method.hpp"
#include "compositing/schedule.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/timeline.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"
#include "tools/study/trace_io.hpp"

#include <memory>
#include <nlohmann/json.hpp>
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
};
MachineSpec resolve_machine(const Scenario& scenario, const RunOverrides& overrides);

// The schedule of a case, for the view's order on the schedule's tree; an n the schedule does
// not allow is a std::invalid_argument naming the method and n.
std::unique_ptr<Schedule> case_schedule(const Scenario& scenario, SceneRenderer& renderer,
                                        const Method& method, const CaseSpec& spec);

// The work trace of a case: its key (subimage cache key + method) and file in the cache.
std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec);
std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec);
std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec, const CompositingTree& tree);
std::string trace_file_for(const CacheOptions& cache, const std::string& key);

// The case file `sortlast case` writes and `sortlast run` reads back (a JSON object):
//   "schema": kCaseSchema, "method", "n", "view",
//   "breakdown_ms_per_proc": one {"cpy", "syn", "com", "cal", "fin", "all"} per processor (ms),
//     the mean over the seeds,
//   "seeds": S, "breakdown_ms_per_seed": S such objects, each the mean over processors,
//   "bytes_per_round_per_proc": one list per round of the schedule, holding per processor the
//     bytes it sent in that round (all its messages of the round),
//   "bytes_sent_total", "bytes_counted_total", "image_max_abs_error", "nonblank_final",
//   "nonblank_p0_mean", "trace_replayed", and "wall_s" (the only wall-clock field).
// Schema 2 had no "seeds" or "breakdown_ms_per_seed" (no noise). Schema 1 (no "schema" key) had
// positional [cpy, syn, com, cal, fin, all] arrays and "bytes_per_stage_per_proc".
inline constexpr int kCaseSchema = 3;
inline constexpr const char* kBreakdownParts[] = {"cpy", "syn", "com", "cal", "fin", "all"};

// The case document from its parts, for cases another engine computes (the dag rung, MPI): per seed
// every processor's breakdown (seconds), per round the bytes each processor sent, and the trace.
nlohmann::json case_document(const CaseSpec& spec,
                             const std::vector<std::vector<sim::Breakdown>>& seeds,
                             const std::vector<std::vector<std::uint64_t>>& bytes_per_round,
                             const CaseTrace& trace, bool replayed, double wall_s);

// Checks a case document's schema and layout; throws std::runtime_error starting with `where`
// (the file it came from) if the schema is not kCaseSchema or a field is missing or misshapen.
void check_case_result(const nlohmann::json& result, const std::string& where);

// Reads and checks a case file (errors name the file).
nlohmann::json read_case_result(const std::string& path);

// Aggregates one (method, n)'s per-view case documents (read_case_result's; means over
// processors and views). The results' per-round byte statistics keep their name "stages".
nlohmann::json aggregate_case(const Scenario& scenario, const MachineSpec& machine,
                              const std::vector<nlohmann::json>& views);

} // namespace sortlast::app
