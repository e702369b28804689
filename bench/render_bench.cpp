// Rendering phase (issue 14): samples per second of the segmented ray caster on 2 threads, for
// view 0 of each scene at n = 64 on its scenario's screen, with what empty-space skipping and
// early ray termination each save. Every scene is read from its scenario file through the
// program's own reader and SceneRenderer, so the volume, transfer function, camera, step and
// decomposition are exactly what `sortlast` renders; only the switch under test changes.
//
//   render/<scene>/all             the renderer's defaults
//   render/<scene>/no-skip         skip_empty = false (every brick sampled)
//   render/<scene>/no-termination  termination above 1 (never reached)
//
// At exit a table per scene gives Msamples/s of `all` and the time and sample ratios of the two
// variants to it (printed from a static destructor, so that main() needs no change). Times are
// the best of the iterations, in wall time and in the process's CPU time (both threads). Where
// the wall and CPU ratios of a variant disagree, the runs did not get the same share of the
// machine (another job, or a vCPU sharing its core) and neither ratio should be trusted.
#include "scene/raycast.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <ctime>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>

namespace {
using namespace sortlast;

constexpr int kProcessors = 64;
constexpr int kView = 0;
constexpr int kThreads = 2; // the figure: samples/s on 2 threads

// Scene name -> scenario file, in the order they are run and reported.
const std::pair<const char*, const char*> kScenes[] = {
    {"belly", "scenarios/table2.toml"},
    {"skull", "scenarios/skull.toml"},
    {"cube", "scenarios/cube.toml"},
    {"chest-ct", "scenarios/chest-ct.toml"},
    {"cranium-ct", "scenarios/cranium-ct.toml"},
};
const char* const kVariants[] = {"all", "no-skip", "no-termination"};

struct LoadedScene {
  std::string name;
  std::unique_ptr<app::SceneRenderer> renderer; // owns the volume
  Camera camera;
  std::unique_ptr<KdDecomposition> kd;
};

// One scene held at a time (the belly is 380 MB): the benchmarks run in registration order, so
// each volume is built or loaded once, outside the timing, and dropped when the next scene starts.
const LoadedScene& scene(const std::string& name, const std::string& scenario_file) {
  static std::unique_ptr<LoadedScene> current;
  if (!current || current->name != name) {
    current.reset();
    auto s = std::make_unique<LoadedScene>();
    s->name = name;
    const app::Scenario scenario = app::load_scenario(app::source_tree_path(scenario_file));
    s->renderer =
        std::make_unique<app::SceneRenderer>(scenario.scene, app::CacheOptions{false, ""});
    s->renderer->volume(); // throws here if a volume file is missing
    s->camera = s->renderer->camera(kView);
    s->kd = std::make_unique<KdDecomposition>(
        s->renderer->decomposition(CompositingTree::standard(kProcessors)));
    current = std::move(s);
  }
  return *current;
}

RenderSettings variant_settings(const app::SceneRenderer& r, const std::string& variant) {
  RenderSettings settings = r.render_settings();
  settings.threads = kThreads;
  if (variant == "no-skip") settings.skip_empty = false;
  if (variant == "no-termination") settings.termination = std::numeric_limits<float>::infinity();
  return settings;
}

// Best wall and CPU times per scene and variant, for the summary.
struct Measured {
  double wall_s = 0;
  double cpu_s = 0; // all threads
  double samples = 0;
  double rays = 0;
  double terminated = 0; // segments stopped early (what no-termination gives back)
};

class Summary {
public:
  void record(const std::string& scene, const std::string& variant, const Measured& m) {
    Measured& best = rows_[scene][variant];
    const double wall = best.wall_s, cpu = best.cpu_s;
    best = m;
    if (wall > 0) best.wall_s = std::min(wall, m.wall_s);
    if (cpu > 0) best.cpu_s = std::min(cpu, m.cpu_s);
  }
  ~Summary() {
    if (rows_.empty()) return; // render/ filtered out
    fmt::print("\nRendering, view 0, n = {}, {} threads. x: time of the variant over `all` (wall, "
               "and process CPU); samples: the variant's over `all`; stopped: segments ended by "
               "early termination\n",
               kProcessors, kThreads);
    fmt::print("{:<11} {:>10} {:>7} {:>7} | {:>7} {:>6} {:>7} | {:>7} {:>6} {:>7}\n", "",
               "Msamples/s", "all ms", "stopped", "no-skip", "", "", "no-term", "", "");
    fmt::print("{:<11} {:>10} {:>7} {:>7} | {:>7} {:>6} {:>7} | {:>7} {:>6} {:>7}\n", "scene", "",
               "", "", "x wall", "x cpu", "samples", "x wall", "x cpu", "samples");
    for (const auto& [name, file] : kScenes) {
      const auto it = rows_.find(name);
      if (it == rows_.end()) continue;
      const auto& v = it->second;
      const auto all = v.find("all");
      if (all == v.end() || all->second.samples == 0) continue;
      const Measured& a = all->second;
      auto ratios = [&](const char* variant) {
        const auto o = v.find(variant);
        if (o == v.end()) return fmt::format("{:>7} {:>6} {:>7}", "-", "-", "-");
        return fmt::format("{:>7.2f} {:>6.2f} {:>7.2f}", o->second.wall_s / a.wall_s,
                           o->second.cpu_s / a.cpu_s, o->second.samples / a.samples);
      };
      fmt::print("{:<11} {:>10.1f} {:>7.0f} {:>6.0f}% | {} | {}\n", name,
                 a.samples / a.wall_s / 1e6, a.wall_s * 1e3,
                 a.rays > 0 ? 100 * a.terminated / a.rays : 0.0, ratios("no-skip"),
                 ratios("no-termination"));
    }
  }

private:
  std::map<std::string, std::map<std::string, Measured>> rows_;
};
Summary summary;

void render_scene(benchmark::State& state, const std::string& name, const std::string& file,
                  const std::string& variant) {
  const LoadedScene* s = nullptr;
  std::unique_ptr<SegmentedRayCaster> caster;
  try {
    s = &scene(name, file);
    caster = std::make_unique<SegmentedRayCaster>(s->renderer->volume(),
                                                  s->renderer->transfer_function(),
                                                  variant_settings(*s->renderer, variant));
  } catch (const std::exception& e) { // e.g. a real CT volume absent from ../shared/data
    state.SkipWithError(fmt::format("{}: skipped: {}", name, e.what()).c_str());
    return;
  }
  RenderStats stats;
  Measured m;
  for (auto _ : state) {
    stats = {};
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock(); // (process CPU time: every thread)
    benchmark::DoNotOptimize(caster->render(s->camera, *s->kd, &stats));
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (m.wall_s == 0 || wall < m.wall_s) m.wall_s = wall;
    if (m.cpu_s == 0 || cpu < m.cpu_s) m.cpu_s = cpu;
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(double(stats.samples), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples"] = double(stats.samples);
  state.counters["rays"] = double(stats.rays);
  state.counters["terminated"] = double(stats.terminated);
  m.samples = double(stats.samples);
  m.rays = double(stats.rays);
  m.terminated = double(stats.terminated);
  summary.record(name, variant, m);
}

// Registered at static initialisation like BENCHMARK(), but with one name per scene and variant.
const bool render_benchmarks_registered = [] {
  for (const auto& [name, file] : kScenes)
    for (const char* variant : kVariants)
      benchmark::RegisterBenchmark(fmt::format("render/{}/{}", name, variant).c_str(), render_scene,
                                   std::string(name), std::string(file), std::string(variant))
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MeasureProcessCPUTime() // the CPU column: both threads, not only the main one
          ->Iterations(3);
  return true;
}();
} // namespace
