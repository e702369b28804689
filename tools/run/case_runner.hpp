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

// One case simulated (live, or replaying its cached trace): every processor's timeline.
struct SimulatedCase {
  std::vector<sim::ActorTimeline> timelines;                // seed 1
  std::vector<std::vector<sim::ActorTimeline>> other_seeds; // seeds 2.. (noise on)
  CaseTrace trace;
  bool replayed = false;
  int rounds = 0;
};

// What a case needs that does not depend on the machine, prepared once in a parent process and
// inherited by the forked child that simulates it (process_pool.hpp): the schedule for the view,
// the work trace's key and file, and the trace itself when the cache holds a valid one.
struct PreparedCase {
  CaseSpec spec;
  std::unique_ptr<Schedule> schedule;
  std::string key, trace_path;
  std::optional<CaseTrace> trace; // read here; empty: read by the child, or the case runs live
  bool trace_on_file = false;     // an intact trace is in the cache, for the child to read
  bool replays() const { return trace || trace_on_file; }
};
// When the trace is read: here, by the parent (TraceRead::Now: cases that share a trace, as a
// sweep's points do), or by the child that simulates the case (TraceRead::InChild: each trace
// used once, as by `run`; the children read them in parallel while the parent only checks the
// file's size and checksum).
enum class TraceRead { Now, InChild };
PreparedCase prepare_case(const Scenario& scenario, SceneRenderer& renderer, const CaseSpec& spec,
                          const CacheOptions& cache, TraceRead read = TraceRead::Now);
// Simulates a prepared case on a machine: replays its trace, or runs the kernels on the cached
// subimages and records the trace; simulate_group does it for a group of cases.
// A group is the cases of one processor count and method, simulated on one engine one after
// another in view order (SimGrid cannot reset its engine, and building one per case cost more
// than the case). Each case starts at the clock where the one before it stopped and reads its
// times from its own start, so it differs from the case alone on a fresh engine by the clock's
// rounding only (2.6e-12 relative at most on a 52-point Table 2 sweep, docs/numerics.md; the
// test "a case run after others on one engine equals the case alone within 1e-9"). Every
// command groups a scenario's cases the same way (case_groups), so a case's numbers do not
// depend on which command ran it, nor on --jobs, --shard or --resume. The network update is
// Full if any case of the group needs it.
SimulatedCase simulate_prepared(const Scenario& scenario, const MachineSpec& machine,
                                const PreparedCase& prepared, SceneRenderer& renderer,
                                const CacheOptions& cache);
std::vector<SimulatedCase> simulate_group(const Scenario& scenario, const MachineSpec& machine,
                                          const std::vector<const PreparedCase*>& cases,
                                          SceneRenderer& renderer, const CacheOptions& cache);
// The groups of a list of cases on a network model: indexes into `specs`, one group per
// (n, method) in order of first appearance, each in view order; one case a group where the
// model cannot run several cases on one engine (cases_share_engine: ns-3).
std::vector<std::vector<std::size_t>> case_groups(const std::vector<CaseSpec>& specs,
                                                  const std::string& model);
bool cases_share_engine(const std::string& model);
// A forked group's two ends (process_pool.hpp): the child simulates the group and returns its
// case documents as JSON text (the group's wall time shared evenly: its cases ran on one
// engine); the parent reads them back, `expected` of them, naming `label` if the text is not that.
std::string simulate_group_text(const Scenario& scenario, const MachineSpec& machine,
                                const std::vector<const PreparedCase*>& cases,
                                SceneRenderer& renderer, const CacheOptions& cache);
std::vector<CaseDocument> group_documents(const std::string& text, std::size_t expected,
                                          const std::string& label);
// The case document of a simulated case (case_result.hpp); wall_s is its only wall-clock field.
CaseDocument case_document(const CaseSpec& spec, const SimulatedCase& run, double wall_s);

// `sortlast case`: one group's cases (the same n and method; case_groups), prepared and
// simulated in this process, in the order given.
std::vector<CaseDocument> run_case_group(const Scenario& scenario,
                                         const std::vector<CaseSpec>& specs,
                                         const RunOverrides& overrides, const CacheOptions& cache);

} // namespace sortlast::app
