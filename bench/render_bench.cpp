// Rendering phase: all 64 subimages of the full-size belly (512 x 512 x 730) at 512 x 512 for
// one view, on every core, with the samples per second the ray caster sustains.
#include "decomposition.hpp"
#include "phantoms.hpp"
#include "raycast.hpp"

#include <benchmark/benchmark.h>
#include <memory>

namespace {
using namespace sortlast;

struct BellyScene {
  Volume volume = make_phantom("belly", phantom_default_dims("belly"));
  TransferFunction tf = default_transfer_function("belly");
  SegmentedRayCaster caster{volume, tf, RenderSettings{}};
};

const BellyScene& belly() {
  static const auto scene = std::make_unique<BellyScene>(); // built once, outside the timing
  return *scene;
}

void render_belly_64(benchmark::State& state) {
  const BellyScene& s = belly();
  const Camera cam = orbit_camera(s.volume.bounds(), ViewSweep{12, 0.0f, 0.0f},
                                  static_cast<int>(state.range(0)), 512, 512, 0.0f);
  const KdDecomposition kd(s.volume.bounds(), 64);
  RenderStats stats;
  for (auto _ : state) {
    stats = {};
    benchmark::DoNotOptimize(s.caster.render(cam, kd, &stats));
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(double(stats.samples), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples"] = double(stats.samples);
  state.counters["rays"] = double(stats.rays);
}
} // namespace

BENCHMARK(render_belly_64)
    ->Arg(0)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
