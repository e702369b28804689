#include "tools/run/case_runner.hpp"

#include "compositing/reference.hpp"
#include "sim/simgrid/case_run.hpp"
#include "sim/simgrid/simulation.hpp"
#include "tools/study/trace_io.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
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

PreparedCase prepare_case(const Scenario& sc, SceneRenderer& renderer, const CaseSpec& spec,
                          const CacheOptions& cache) {
  PreparedCase p;
  p.spec = spec;
  p.schedule = case_schedule(sc, renderer, method_by_name(spec.method), spec);
  p.key = trace_key(renderer, spec, p.schedule->tree());
  p.trace_path = trace_file_for(cache, p.key);
  if (cache.enabled && std::filesystem::exists(p.trace_path)) {
    try {
      CaseTrace trace = read_trace(p.trace_path);
      if (trace.key == p.key && trace.processors.size() == static_cast<std::size_t>(spec.n))
        p.trace = std::move(trace);
    } catch (const std::runtime_error& e) {
      fmt::print(stderr, "sortlast: warning: {} (recording it again)\n", e.what());
    }
  }
  return p;
}

SimulatedCase simulate_prepared(const Scenario& sc, const MachineSpec& machine,
                                const PreparedCase& p, SceneRenderer& renderer,
                                const CacheOptions& cache) {
  const CaseSpec& spec = p.spec;
  const Schedule& schedule = *p.schedule;
  sim::SimulationConfig config = simulation_config(sc, machine);
  config.network_update = sim::network_update_for(schedule);
  sim::Simulation simulation(config, spec.n); // validates before pixels
  CaseTrace trace;
  std::vector<sim::ActorTimeline> timelines;
  if (p.trace) {
    trace = *p.trace;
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
  return {std::move(timelines), std::move(others), std::move(trace), p.trace.has_value(),
          schedule.rounds()};
}

SimulatedCase simulate_case(const Scenario& sc, const CaseSpec& spec, const RunOverrides& overrides,
                            const CacheOptions& cache) {
  const MachineSpec machine = resolve_machine(sc, overrides);
  SceneRenderer renderer(sc.scene, cache);
  const PreparedCase prepared = prepare_case(sc, renderer, spec, cache);
  return simulate_prepared(sc, machine, prepared, renderer, cache);
}

CaseDocument run_case(const Scenario& sc, const CaseSpec& spec, const RunOverrides& overrides,
                      const CacheOptions& cache) {
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedCase run = simulate_case(sc, spec, overrides, cache);
  return case_document(
      spec, run, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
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
