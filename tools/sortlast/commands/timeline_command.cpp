// `sortlast timeline`: one case's per-processor, per-round intervals (copy, wait, transfer,
// composite, then finish), as the study's Fig. 4 draws them, written as JSON; --png draws them
// with tools/plot.py, --chrome-trace writes them for Perfetto's UI and chrome://tracing.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"
#include "tools/sortlast/python_plot.hpp"

#include "tools/run/case_runner.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/store/code_version.hpp"
#include "tools/study/chrome_trace.hpp"

#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct TimelineOptions {
  std::string scenario, json, png, chrome;
  app::CaseSpec spec;
  app::RunOverrides overrides;
  app::CacheOptions cache;
  app::SceneOverrides scene;
};

nlohmann::json timeline_json(const app::Scenario& sc, const TimelineOptions& o,
                             const app::SimulatedCase& run) {
  double t_all = 0;
  for (const sim::ActorTimeline& a : run.timelines)
    t_all = std::max(t_all, a.end);
  nlohmann::json procs = nlohmann::json::array();
  for (std::size_t r = 0; r < run.timelines.size(); ++r) {
    const sim::ActorTimeline& a = run.timelines[r];
    nlohmann::json intervals = nlohmann::json::array();
    for (std::size_t k = 0; k < a.stages.size(); ++k)
      for (const sim::Interval& i : a.stages[k].intervals)
        intervals.push_back({{"round", k + 1},
                             {"phase", sim::to_string(i.phase)},
                             {"begin_ms", i.begin * 1e3},
                             {"end_ms", i.end * 1e3}});
    intervals.push_back({{"round", nullptr},
                         {"phase", "finish"},
                         {"begin_ms", a.end * 1e3},
                         {"end_ms", t_all * 1e3}});
    procs.push_back({{"rank", r}, {"end_ms", a.end * 1e3}, {"intervals", intervals}});
  }
  return {{"schema", 1},
          {"scenario", sc.path},
          {"code_version", app::code_version()},
          {"method", o.spec.method},
          {"n", o.spec.n},
          {"view", o.spec.view},
          {"platform", o.overrides.platform.empty() ? sc.run.platform : o.overrides.platform},
          {"model", o.overrides.model.empty() ? sc.run.model : o.overrides.model},
          {"trace_replayed", run.replayed},
          {"t_all_ms", t_all * 1e3},
          {"processors", procs}};
}
} // namespace

void register_timeline(CLI::App& app) {
  auto o = std::make_shared<TimelineOptions>();
  CLI::App* cmd = app.add_subcommand(
      "timeline", "One case's copy / wait / transfer / composite intervals per processor and round "
                  "(the study's Fig. 4)");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  cmd->add_option("--method", o->spec.method, "method (default BS, as the study's figure)")
      ->check(method_name());
  cmd->add_option("--n", o->spec.n, "processors (default 32, as the study's figure)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--view", o->spec.view, "view index in the sweep")->check(view_index());
  cmd->add_option("--json", o->json, "write the intervals as JSON (default: not written)");
  cmd->add_option("--png", o->png, "also draw them (tools/plot.py timeline, python3-matplotlib)");
  cmd->add_option("--chrome-trace", o->chrome,
                  "also write the Trace Event Format (JSON) for Perfetto's UI or chrome://tracing: "
                  "a track per processor, a slice per interval, a flow per message");
  cmd->add_option("--paje", o->overrides.paje,
                  "also write SimGrid's Paje trace of the actors' states (for Vite or Paje)");
  cmd->add_option("--cache-dir", o->cache.directory, "subimage and work-trace cache")
      ->capture_default_str();
  add_scene_options(cmd, o->scene);
  add_machine_options(cmd, o->overrides);
  o->spec.method = "BS";
  o->spec.n = 32;
  cmd->callback([o] {
    app::Scenario sc = app::load_scenario(o->scenario);
    app::apply_scene_overrides(sc, o->scene);
    if (const std::string refusal = app::frame_refusal(sc.scene, o->spec.n); !refusal.empty())
      throw CLI::ValidationError("--n", refusal);
    if (o->spec.view >= sc.scene.sweep.views)
      throw app::ScenarioError(fmt::format("--view {}: the scenario {} has views 0..{}",
                                           o->spec.view, o->scenario, sc.scene.sweep.views - 1));
    const app::MachineSpec machine = app::resolve_machine(sc, o->overrides);
    app::SceneRenderer renderer(sc.scene, o->cache);
    const app::PreparedCase prepared = app::prepare_case(sc, renderer, o->spec, o->cache);
    const app::SimulatedCase run =
        app::simulate_prepared(sc, machine, prepared, renderer, o->cache);
    const nlohmann::json j = timeline_json(sc, *o, run);
    // no file that was not asked for: --png alone draws from a temporary one beside the figure
    const std::string json =
        !o->json.empty() ? o->json
        : o->png.empty() ? std::string()
                         : std::filesystem::path(o->png).replace_extension(".tmp.json").string();
    if (!json.empty())
      app::write_atomically(json, [&](std::ostream& os) { os << j.dump(1) << '\n'; });
    if (!o->chrome.empty()) {
      nlohmann::json about = j;
      about.erase("processors");
      const nlohmann::json trace =
          app::chrome_trace(run.timelines, *prepared.schedule,
                            fmt::format("{} n = {} view {} (sortlast, simulated)", o->spec.method,
                                        o->spec.n, o->spec.view),
                            about);
      app::write_atomically(o->chrome, [&](std::ostream& os) { os << trace.dump() << '\n'; });
    }
    print_machine(machine);
    // the breakdown the intervals add up to, for the reader
    fmt::print("{} n = {} view {}: T_all {:.2f} ms; {}\n", o->spec.method, o->spec.n, o->spec.view,
               j["t_all_ms"].get<double>(),
               o->json.empty() ? "intervals not written (--json FILE writes them)"
                               : "intervals in " + o->json);
    if (!o->png.empty()) {
      const app::RemovedAtExit temporary(o->json.empty() ? json : std::string());
      run_plot({"timeline", json, "--png", o->png});
    }
  });
}

} // namespace sortlast::cli
