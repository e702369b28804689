#include "tools/run/case_runner.hpp"

#include "compositing/reference.hpp"
#include "sim/simgrid/case_run.hpp"
#include "sim/simgrid/simulation.hpp"
#include "tools/study/trace_io.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <string>

namespace sortlast::app {

sim::SimulationConfig simulation_config(const Scenario& sc, const MachineSpec& machine) {
  sim::SimulationConfig config;
  config.platform = machine.platform;
  config.model = machine.model;
  config.crosstraffic = sc.run.crosstraffic;
  config.precision = sc.run.precision;
  config.processors_per_node = sc.run.processors_per_node;
  config.costs = machine.calibration.costs;
  config.noise = machine.noise;
  config.paje_file = machine.paje;
  config.replay = machine.replay;
  return config;
}

namespace {
// The cached trace of a case, or nothing (a damaged or foreign one is recorded again, live).
std::optional<CaseTrace> read_cached_trace(const PreparedCase& p) {
  try {
    CaseTrace trace = read_trace(p.trace_path);
    if (trace.key == p.key && trace.processors.size() == static_cast<std::size_t>(p.spec.n))
      return trace;
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "sortlast: warning: {} (recording it again)\n", e.what());
  }
  return std::nullopt;
}
} // namespace

PreparedCase prepare_case(const Scenario& sc, SceneRenderer& renderer, const CaseSpec& spec,
                          const CacheOptions& cache, TraceRead read) {
  PreparedCase p;
  p.spec = spec;
  p.schedule = case_schedule(sc, renderer, method_by_name(spec.method), spec);
  p.key = trace_key(renderer, spec, p.schedule->tree());
  p.trace_path = trace_file_for(cache, p.key);
  if (!cache.enabled || !std::filesystem::exists(p.trace_path)) return p;
  if (read == TraceRead::InChild) p.trace_on_file = trace_file_intact(p.trace_path);
  // read now, or said why not now: a damaged entry is named here, once, and recorded again
  if (!p.trace_on_file) p.trace = read_cached_trace(p);
  return p;
}

namespace {
// One case on an engine that may have run others before it: its times are read from its own
// start (the timelines' origin), so only the clock's rounding tells it from a fresh engine.
SimulatedCase simulate_on(sim::Simulation& simulation, const MachineSpec& machine,
                          const PreparedCase& p, SceneRenderer& renderer,
                          const CacheOptions& cache) {
  const CaseSpec& spec = p.spec;
  const Schedule& schedule = *p.schedule;
  CaseTrace trace;
  std::vector<sim::ActorTimeline> timelines;
  std::optional<CaseTrace> recorded = p.trace;
  if (!recorded && p.trace_on_file) recorded = read_cached_trace(p);
  const bool replayed = recorded.has_value();
  if (recorded) {
    trace = std::move(*recorded);
    timelines = sim::run_replay(simulation, schedule, trace.processors, 1);
  } else {
    const RenderedView rv = renderer.render(schedule.tree(), spec.view);
    // the reference first, streaming over the sparse subimages: no dense copies are kept
    const ImageD reference = composite_reference_double(rv.subimages, schedule.front_to_back());
    double p0 = 0;
    for (const SparseSubimage& s : rv.subimages)
      p0 += double(s.nonblank());
    sim::LiveRun live =
        sim::run_live(simulation, method_by_name(spec.method), schedule, rv.subimages, 1);
    timelines = std::move(live.timelines);
    trace.key = p.key;
    trace.processors = std::move(live.trace);
    trace.image_max_abs_error = max_abs_difference(live.final_image, reference);
    trace.nonblank_final = live.final_image.count_nonblank();
    trace.nonblank_p0_mean = p0 / double(rv.subimages.size());
    if (cache.enabled) write_trace(p.trace_path, trace);
  }
  // more noise draws: the same work, replayed (the engine runs one case after another)
  std::vector<std::vector<sim::ActorTimeline>> others;
  for (int seed = 2; seed <= machine.seeds; ++seed)
    others.push_back(
        sim::run_replay(simulation, schedule, trace.processors, static_cast<std::uint64_t>(seed)));
  return {std::move(timelines), std::move(others), std::move(trace), replayed, schedule.rounds()};
}
} // namespace

bool cases_share_engine(const std::string& model) {
  // ns-3 keeps a simulator of its own beside SimGrid's clock: a second case on the same engine
  // never sees its messages arrive (measured: "a message never came")
  return model != "ns-3";
}

std::vector<std::vector<std::size_t>> case_groups(const std::vector<CaseSpec>& specs,
                                                  const std::string& model) {
  std::vector<std::vector<std::size_t>> groups;
  if (!cases_share_engine(model)) {
    for (std::size_t i = 0; i < specs.size(); ++i)
      groups.push_back({i});
    return groups;
  }
  std::map<std::pair<int, std::string>, std::size_t> group_of;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const auto [at, fresh] = group_of.try_emplace({specs[i].n, specs[i].method}, groups.size());
    if (fresh) groups.emplace_back();
    groups[at->second].push_back(i);
  }
  for (auto& g : groups)
    std::stable_sort(g.begin(), g.end(),
                     [&](std::size_t a, std::size_t b) { return specs[a].view < specs[b].view; });
  return groups;
}

std::vector<SimulatedCase> simulate_group(const Scenario& sc, const MachineSpec& machine,
                                          const std::vector<const PreparedCase*>& cases,
                                          SceneRenderer& renderer, const CacheOptions& cache) {
  if (cases.empty()) return {};
  if (cases.size() > 1 && !cases_share_engine(machine.model))
    throw std::invalid_argument(
        fmt::format("simulate_group: the {} model runs one case an engine", machine.model));
  std::vector<const Schedule*> schedules;
  for (const PreparedCase* p : cases) {
    if (p->spec.n != cases.front()->spec.n)
      throw std::invalid_argument("simulate_group: cases of different processor counts");
    schedules.push_back(p->schedule.get());
  }
  sim::SimulationConfig config = simulation_config(sc, machine);
  config.network_update = sim::network_update_for(schedules);
  sim::Simulation simulation(config, cases.front()->spec.n); // validates before pixels
  std::vector<SimulatedCase> out;
  out.reserve(cases.size());
  for (const PreparedCase* p : cases)
    out.push_back(simulate_on(simulation, machine, *p, renderer, cache));
  return out;
}

std::string simulate_group_text(const Scenario& sc, const MachineSpec& machine,
                                const std::vector<const PreparedCase*>& cases,
                                SceneRenderer& renderer, const CacheOptions& cache) {
  const auto c0 = std::chrono::steady_clock::now();
  const std::vector<SimulatedCase> runs = simulate_group(sc, machine, cases, renderer, cache);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count() /
                      double(std::max<std::size_t>(1, runs.size()));
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < runs.size(); ++k)
    out.push_back(to_json(case_document(cases[k]->spec, runs[k], wall)));
  return out.dump();
}

std::vector<CaseDocument> group_documents(const std::string& text, std::size_t expected,
                                          const std::string& label) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: unreadable result ({})", label, e.what()));
  }
  if (!j.is_array() || j.size() != expected)
    throw std::runtime_error(fmt::format("{}: expected {} case documents", label, expected));
  std::vector<CaseDocument> docs;
  docs.reserve(expected);
  for (const nlohmann::json& d : j)
    docs.push_back(case_document_from_json(d, label));
  return docs;
}

SimulatedCase simulate_prepared(const Scenario& sc, const MachineSpec& machine,
                                const PreparedCase& p, SceneRenderer& renderer,
                                const CacheOptions& cache) {
  return std::move(simulate_group(sc, machine, {&p}, renderer, cache).front());
}

std::vector<CaseDocument> run_case_group(const Scenario& sc, const std::vector<CaseSpec>& specs,
                                         const RunOverrides& overrides, const CacheOptions& cache) {
  const auto t0 = std::chrono::steady_clock::now();
  const MachineSpec machine = resolve_machine(sc, overrides);
  SceneRenderer renderer(sc.scene, cache);
  std::vector<PreparedCase> prepared;
  std::vector<const PreparedCase*> members;
  prepared.reserve(specs.size());
  members.reserve(specs.size());
  for (const CaseSpec& spec : specs)
    prepared.push_back(prepare_case(sc, renderer, spec, cache));
  for (const PreparedCase& p : prepared)
    members.push_back(&p);
  const std::vector<SimulatedCase> runs = simulate_group(sc, machine, members, renderer, cache);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                      double(std::max<std::size_t>(1, runs.size()));
  std::vector<CaseDocument> docs;
  for (std::size_t k = 0; k < runs.size(); ++k)
    docs.push_back(case_document(specs[k], runs[k], wall));
  return docs;
}

CaseDocument case_document(const CaseSpec& spec, const SimulatedCase& run, double wall_s) {
  // per seed, every processor's breakdown; per round, the bytes each processor sent
  std::vector<std::vector<sim::Breakdown>> seeds{sim::breakdowns(run.timelines)};
  for (const auto& other : run.other_seeds)
    seeds.push_back(sim::breakdowns(other));
  std::vector<std::vector<std::uint64_t>> bytes(static_cast<std::size_t>(run.rounds));
  for (int k = 0; k < run.rounds; ++k)
    for (const sim::ActorTimeline& a : run.timelines)
      bytes[static_cast<std::size_t>(k)].push_back(
          a.stages[static_cast<std::size_t>(k)].bytes_sent);
  return case_document(spec, seeds, bytes, run.trace, run.replayed, wall_s);
}

} // namespace sortlast::app
