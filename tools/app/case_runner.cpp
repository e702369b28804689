#include "case_runner.hpp"

#include "case_run.hpp"
#include "reference.hpp"
#include "schedules/registry.hpp"
#include "simulation.hpp"
#include "trace_io.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <string>

namespace sortlast::app {

MachineSpec resolve_machine(const Scenario& sc, const RunOverrides& ov) {
  MachineSpec m;
  m.platform = sim::load_platform(ov.platform.empty() ? sc.run.platform : ov.platform,
                                  sc.run.platform_dir, ov.platform_patch.get());
  const std::string costs = !ov.costs.empty()       ? ov.costs
                            : !sc.run.costs.empty() ? sc.run.costs
                                                    : m.platform.calibration;
  if (costs.empty())
    throw std::runtime_error(fmt::format(
        "{}: no calibration file (set platform.calibration or run.costs)", m.platform.file));
  m.calibration = sim::load_calibration(costs);
  if (m.calibration.network && m.calibration.network->platform == m.platform.name) {
    auto patched = [&](const char* key) {
      return ov.platform_patch && (*ov.platform_patch)["network"][key].node() != nullptr;
    };
    if (!patched("latency_s")) m.platform.latency_s = m.calibration.network->latency_s;
    if (!patched("bandwidth_Bps")) m.platform.bandwidth_Bps = m.calibration.network->bandwidth_Bps;
  }
  for (const auto& [name, value] : ov.cost_values)
    sim::cost_parameter(m.calibration.costs, name) = value;
  m.model = sim::check_network_model(ov.model.empty() ? sc.run.model : ov.model);
  if (m.model == "ns-3" && !m.platform.topology.star()) // before anything is rendered
    throw std::invalid_argument(fmt::format(
        "the ns-3 model runs the star topology only (platform {} is a {}): use CM02, LV08 or SMPI",
        m.platform.name, m.platform.topology.kind));
  if (!ov.noise.empty() && ov.noise != "on" && ov.noise != "off")
    throw std::invalid_argument(fmt::format("--noise {}: expected on or off", ov.noise));
  m.noise = ov.noise.empty() ? sc.run.noise : ov.noise == "on";
  m.seeds = ov.seeds > 0 ? ov.seeds : sc.run.seeds;
  if (m.noise && !m.platform.noise.any())
    throw std::invalid_argument(fmt::format(
        "noise = \"on\" but {} has no [noise] parameters (detours or jitter)", m.platform.file));
  if (!m.noise) m.seeds = 1;
  m.paje = ov.paje;
  return m;
}

// The schedule of a case, for the view's order on the schedule's tree.
std::unique_ptr<Schedule> case_schedule(const Scenario& sc, SceneRenderer& renderer,
                                        const Method& method, const CaseSpec& spec) {
  try {
    return make_schedule(method.schedule, {sc.scene.width, sc.scene.height, spec.n,
                                           [&](const CompositingTree& tree) {
                                             return renderer.visibility(tree, spec.view);
                                           }});
  } catch (const std::invalid_argument& e) { // name the method and n the user wrote
    throw std::invalid_argument(
        fmt::format("method {}, n = {}: {}", spec.method, spec.n, e.what()));
  }
}

namespace {
std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec, const CompositingTree& tree) {
  return renderer.cache_key(tree, spec.view) + " method=" + spec.method +
         " trace=" + std::to_string(kTraceSchema) + " kernels=" + std::to_string(kKernelVersion);
}
std::string trace_file_for(const CacheOptions& cache, const std::string& key) {
  return (std::filesystem::path(cache.directory) /
          fmt::format("{:016x}.trace.json", fnv1a64(key.data(), key.size())))
      .string();
}
} // namespace

std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec) {
  return trace_key(renderer, spec, schedule_tree(method_by_name(spec.method).schedule, spec.n));
}

std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec) {
  return trace_file_for(cache, trace_key(renderer, spec));
}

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
  sim::Simulation simulation(simulation_config(sc, machine), spec.n); // validates before pixels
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

nlohmann::json run_case(const Scenario& sc, const CaseSpec& spec, const RunOverrides& overrides,
                        const CacheOptions& cache) {
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedCase run = simulate_case(sc, spec, overrides, cache);
  return case_document(
      spec, run, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

nlohmann::json case_document(const CaseSpec& spec, const SimulatedCase& run, double wall_s) {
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

nlohmann::json case_document(const CaseSpec& spec,
                             const std::vector<std::vector<sim::Breakdown>>& seeds,
                             const std::vector<std::vector<std::uint64_t>>& bytes_per_round,
                             const CaseTrace& trace, bool replayed, double wall_s) {
  nlohmann::json j;
  j["schema"] = kCaseSchema;
  j["method"] = spec.method;
  j["n"] = spec.n;
  j["view"] = spec.view;
  // per processor: the mean over the seeds; per seed: the mean over the processors
  auto to_json = [](const double(&ms)[6]) {
    nlohmann::json o;
    for (int i = 0; i < 6; ++i)
      o[kBreakdownParts[i]] = ms[i];
    return o;
  };
  auto parts_ms = [](const sim::Breakdown& b, double(&ms)[6]) {
    const double v[6] = {b.cpy, b.syn, b.com, b.cal, b.fin, b.all()};
    for (int i = 0; i < 6; ++i)
      ms[i] = v[i] * 1e3;
  };
  nlohmann::json per_proc = nlohmann::json::array();
  for (std::size_t r = 0; r < seeds.front().size(); ++r) {
    double mean[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& seed : seeds) {
      double ms[6];
      parts_ms(seed[r], ms);
      for (int i = 0; i < 6; ++i)
        mean[i] += seeds.size() == 1 ? ms[i] : ms[i] / double(seeds.size());
    }
    per_proc.push_back(to_json(mean));
  }
  nlohmann::json per_seed = nlohmann::json::array();
  for (const auto& seed : seeds) {
    double mean[6] = {0, 0, 0, 0, 0, 0};
    for (const sim::Breakdown& b : seed) {
      double ms[6];
      parts_ms(b, ms);
      for (int i = 0; i < 6; ++i)
        mean[i] += ms[i] / double(seed.size());
    }
    per_seed.push_back(to_json(mean));
  }
  j["seeds"] = seeds.size();
  j["breakdown_ms_per_seed"] = per_seed;
  j["breakdown_ms_per_proc"] = per_proc;
  j["bytes_per_round_per_proc"] = bytes_per_round;
  std::uint64_t traced = 0, simulated = 0;
  for (std::size_t k = 0; k < bytes_per_round.size(); ++k)
    for (std::size_t r = 0; r < bytes_per_round[k].size(); ++r) {
      simulated += bytes_per_round[k][r];
      traced += trace.processors[r].stages[k].bytes_sent();
    }
  j["bytes_sent_total"] = simulated;
  j["bytes_counted_total"] = traced; // from the kernels' counters: must equal the simulated bytes
  j["image_max_abs_error"] = trace.image_max_abs_error;
  j["nonblank_final"] = trace.nonblank_final;
  j["nonblank_p0_mean"] = trace.nonblank_p0_mean;
  j["trace_replayed"] = replayed;
  j["wall_s"] = wall_s;
  return j;
}

void check_case_result(const nlohmann::json& j, const std::string& where) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(fmt::format("{}: case file {}", where, what));
  };
  if (!j.is_object()) fail("is not a JSON object");
  const nlohmann::json* schema = j.contains("schema") ? &j["schema"] : nullptr;
  if (!schema || !schema->is_number_integer() || schema->get<long long>() != kCaseSchema)
    fail(fmt::format("has schema {}, expected {} (written by another version of sortlast: "
                     "run the case again)",
                     !schema ? std::string("1 (no \"schema\" field)") : schema->dump(),
                     kCaseSchema));
  for (const char* key :
       {"method", "n", "view", "breakdown_ms_per_proc", "seeds", "breakdown_ms_per_seed",
        "bytes_per_round_per_proc", "bytes_sent_total", "bytes_counted_total",
        "image_max_abs_error", "nonblank_final", "nonblank_p0_mean", "wall_s"})
    if (!j.contains(key)) fail(fmt::format("has no \"{}\"", key));
  const nlohmann::json& procs = j["breakdown_ms_per_proc"];
  if (!procs.is_array() || procs.empty()) fail("has no processors in \"breakdown_ms_per_proc\"");
  if (!j["n"].is_number_integer() ||
      j["n"].get<long long>() != static_cast<long long>(procs.size()))
    fail(fmt::format("has n = {} but {} processors in \"breakdown_ms_per_proc\"", j["n"].dump(),
                     procs.size()));
  for (std::size_t r = 0; r < procs.size(); ++r)
    for (const char* part : kBreakdownParts)
      if (!procs[r].is_object() || !procs[r].contains(part) || !procs[r][part].is_number())
        fail(fmt::format("has no number \"{}\" in breakdown_ms_per_proc[{}]", part, r));
  const nlohmann::json& rounds = j["bytes_per_round_per_proc"];
  if (!rounds.is_array()) fail("has no list \"bytes_per_round_per_proc\"");
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    if (!rounds[k].is_array() || rounds[k].size() != procs.size())
      fail(fmt::format("bytes_per_round_per_proc[{}] is not a list of {} processors' bytes", k,
                       procs.size()));
    for (const auto& x : rounds[k])
      if (!x.is_number()) fail(fmt::format("bytes_per_round_per_proc[{}] holds a non-number", k));
  }
}

nlohmann::json read_case_result(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the case file", path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: case file is not valid JSON ({})", path, e.what()));
  }
  check_case_result(j, path);
  return j;
}

} // namespace sortlast::app
