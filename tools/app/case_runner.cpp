#include "case_runner.hpp"

#include "reference.hpp"
#include "simulation.hpp"
#include "trace_io.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <string>

namespace sortlast::app {

MachineSpec resolve_machine(const Scenario& sc, const RunOverrides& ov) {
  MachineSpec m;
  m.platform =
      sim::load_platform(ov.platform.empty() ? sc.run.platform : ov.platform, sc.run.platform_dir);
  const std::string costs = !ov.costs.empty()       ? ov.costs
                            : !sc.run.costs.empty() ? sc.run.costs
                                                    : m.platform.calibration;
  if (costs.empty())
    throw std::runtime_error(fmt::format(
        "{}: no calibration file (set platform.calibration or run.costs)", m.platform.file));
  m.calibration = sim::load_calibration(costs);
  if (m.calibration.network && m.calibration.network->platform == m.platform.name) {
    m.platform.latency_s = m.calibration.network->latency_s;
    m.platform.bandwidth_Bps = m.calibration.network->bandwidth_Bps;
  }
  m.model = sim::check_network_model(ov.model.empty() ? sc.run.model : ov.model);
  return m;
}

namespace {
// Runs the kernels on the pixels inside the simulation and records the trace.
struct LiveCase {
  std::vector<ProcessorCompositor> compositors;
  CaseTrace trace;
};

CaseTrace finish_live(LiveCase& live, const std::vector<Image>& subimages,
                      const BinarySwapSchedule& schedule) {
  CaseTrace& t = live.trace;
  for (int r = 0; r < schedule.processors(); ++r)
    for (int k = 1; k <= schedule.stages(); ++k) {
      StageRecord& rec =
          t.processors[static_cast<std::size_t>(r)].stages[static_cast<std::size_t>(k - 1)];
      const StageStep st = schedule.step(r, k);
      rec.partner = st.partner;
      rec.partner_depth = st.partner_depth;
    }
  const Image final_image = gather(live.compositors);
  const auto order = schedule.order().front_to_back(schedule.processors());
  t.image_max_abs_error =
      max_abs_difference(final_image, composite_reference_double(subimages, order));
  t.nonblank_final = final_image.count_nonblank();
  double p0 = 0;
  for (const Image& im : subimages)
    p0 += double(im.count_nonblank());
  t.nonblank_p0_mean = p0 / double(subimages.size());
  return t;
}
} // namespace

std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec) {
  return renderer.cache_key(spec.n, spec.view) + " method=" + spec.method +
         " kernels=" + std::to_string(kKernelVersion);
}

std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec) {
  const std::string key = trace_key(renderer, spec);
  return (std::filesystem::path(cache.directory) /
          fmt::format("{:016x}.trace.json", fnv1a64(key.data(), key.size())))
      .string();
}

nlohmann::json run_case(const Scenario& sc, const CaseSpec& spec, const RunOverrides& overrides,
                        const CacheOptions& cache) {
  const auto t0 = std::chrono::steady_clock::now();
  const MachineSpec machine = resolve_machine(sc, overrides);
  const Method& method = method_by_name(spec.method);
  SceneRenderer renderer(sc.scene, cache);
  const BinarySwapSchedule schedule(method.splitting, sc.scene.width, sc.scene.height, spec.n,
                                    renderer.visibility(spec.n, spec.view));
  const std::string key = trace_key(renderer, spec);
  const std::string trace_path = trace_file(renderer, cache, spec);

  sim::SimulationConfig config;
  config.platform = machine.platform;
  config.model = machine.model;
  config.crosstraffic = sc.run.crosstraffic;
  config.precision = sc.run.precision;
  config.processors_per_node = sc.run.processors_per_node;
  config.costs = machine.calibration.costs;
  sim::Simulation simulation(config, spec.n); // validates before any pixel work

  CaseTrace trace;
  bool replayed = false;
  if (cache.enabled && std::filesystem::exists(trace_path)) {
    try {
      trace = read_trace(trace_path);
      replayed = trace.key == key && trace.processors.size() == static_cast<std::size_t>(spec.n);
    } catch (const std::runtime_error& e) {
      fmt::print(stderr, "sortlast: warning: {} (recording it again)\n", e.what());
    }
  }
  std::vector<sim::ActorTimeline> timelines;
  std::vector<std::unique_ptr<sim::WorkSource>> sources;
  if (replayed) {
    for (const ProcessorTrace& p : trace.processors)
      sources.push_back(std::make_unique<sim::ReplayWork>(p));
    timelines = simulation.run(schedule, sources);
  } else {
    const RenderedView rv = renderer.render(spec.n, spec.view);
    std::vector<Image> subimages;
    for (const SparseSubimage& s : rv.subimages)
      subimages.push_back(s.to_dense());
    LiveCase live;
    live.trace.key = key;
    live.trace.processors.resize(static_cast<std::size_t>(spec.n));
    live.compositors.reserve(static_cast<std::size_t>(spec.n));
    for (int r = 0; r < spec.n; ++r) {
      live.compositors.emplace_back(method, schedule, r, subimages[static_cast<std::size_t>(r)]);
      live.trace.processors[static_cast<std::size_t>(r)].prepare =
          live.compositors.back().prepare();
      live.trace.processors[static_cast<std::size_t>(r)].final_region =
          live.compositors.back().owned();
    }
    for (int r = 0; r < spec.n; ++r)
      sources.push_back(
          std::make_unique<sim::LiveWork>(live.compositors[static_cast<std::size_t>(r)],
                                          live.trace.processors[static_cast<std::size_t>(r)]));
    timelines = simulation.run(schedule, sources);
    trace = finish_live(live, subimages, schedule);
    if (cache.enabled) write_trace(trace_path, trace);
  }

  nlohmann::json j;
  j["method"] = spec.method;
  j["n"] = spec.n;
  j["view"] = spec.view;
  nlohmann::json per_proc = nlohmann::json::array();
  for (const sim::Breakdown& b : sim::breakdowns(timelines))
    per_proc.push_back(
        {b.cpy * 1e3, b.syn * 1e3, b.com * 1e3, b.cal * 1e3, b.fin * 1e3, b.all() * 1e3});
  j["breakdown_ms_per_proc"] = per_proc;
  nlohmann::json bytes = nlohmann::json::array();
  for (int k = 0; k < schedule.stages(); ++k) {
    nlohmann::json stage = nlohmann::json::array();
    for (const sim::ActorTimeline& a : timelines)
      stage.push_back(a.stages[static_cast<std::size_t>(k)].bytes_sent);
    bytes.push_back(stage);
  }
  j["bytes_per_stage_per_proc"] = bytes;
  std::uint64_t traced = 0, simulated = 0;
  for (std::size_t r = 0; r < timelines.size(); ++r)
    for (std::size_t k = 0; k < timelines[r].stages.size(); ++k) {
      simulated += timelines[r].stages[k].bytes_sent;
      traced += trace.processors[r].stages[k].bytes_sent();
    }
  j["bytes_sent_total"] = simulated;
  j["bytes_counted_total"] = traced; // from the kernels' counters: must equal the simulated bytes
  j["image_max_abs_error"] = trace.image_max_abs_error;
  j["nonblank_final"] = trace.nonblank_final;
  j["nonblank_p0_mean"] = trace.nonblank_p0_mean;
  j["trace_replayed"] = replayed;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return j;
}

} // namespace sortlast::app
