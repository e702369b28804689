// sortlast-bench: throughput of the compositing kernels at 512^2 and 2048^2, dense and sparse,
// with copy and triad memory-bandwidth baselines measured in the same run.
//
// Bytes counted per kernel are the bytes it must move at least (16 B per pixel read or
// written), so "fraction of bandwidth" says how close a kernel runs to the memory system.
#include "bandwidth_report.hpp"
#include "memory_levels.hpp"

#include "bounding.hpp"
#include "footprint.hpp"
#include "over.hpp"
#include "rle.hpp"
#include "synthetic.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <unistd.h>

using namespace sortlast;

namespace {

// Dense: every pixel non-blank. Sparse: one subimage of the random-blob scene, shaped like what
// a processor renders of its sub-volume (a few filled ellipses, mostly blank screen).
const Image& test_image(int side, bool dense) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Image>> cache;
  auto& slot = cache[{side, dense}];
  if (!slot)
    slot = std::make_unique<Image>(dense ? random_sparse(side, side, 1.0, 7)
                                         : random_blob_scene(side, side, 1, 7)[0]);
  return *slot;
}

Footprint whole(int side) {
  return make_footprint(Region::whole(side, side), RectMode::None, Rect{}, RowSpans(side));
}

void set_rates(benchmark::State& state, double pixels, double bytes) {
  state.SetItemsProcessed(static_cast<std::int64_t>(pixels) * state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}

void baseline_copy(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<float> a(n, 1.0f), b(n, 2.0f);
  for (auto _ : state) {
    std::copy(b.begin(), b.end(), a.begin());
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  set_rates(state, 0, 2.0 * sizeof(float) * n); // read b, write a
}

void baseline_triad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<float> a(n, 0.0f), b(n, 1.0f), c(n, 2.0f);
  const float s = 3.0f;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i)
      a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  set_rates(state, 0, 3.0 * sizeof(float) * n); // read b and c, write a
}

void over_kernel(benchmark::State& state, int side, bool dense) {
  const Image& front = test_image(side, dense);
  Image back = test_image(side, true);
  for (auto _ : state) {
    composite_span<Depth::ReceivedInFront>(back.pixels().data(), front.pixels().data(),
                                           back.area());
    benchmark::DoNotOptimize(back.pixels().data());
    benchmark::ClobberMemory();
  }
  set_rates(state, double(back.area()), 48.0 * double(back.area())); // read 2, write 1
}

void br_kernel(benchmark::State& state, int side, bool dense, bool multiple) {
  const Image& im = test_image(side, dense);
  WorkCounters c;
  for (auto _ : state) {
    c = {};
    if (multiple)
      benchmark::DoNotOptimize(compute_mbr(im, Region::whole(side, side), c));
    else
      benchmark::DoNotOptimize(compute_br(im, Region::whole(side, side), c));
  }
  set_rates(state, double(im.area()), 16.0 * double(c.scanned)); // pixels actually examined
}

void rle_encode_kernel(benchmark::State& state, int side, bool dense) {
  const Image& im = test_image(side, dense);
  const Footprint f = whole(side);
  WorkCounters c;
  RleStream s; // a long-lived send buffer, as an implementation keeps one
  for (auto _ : state) {
    rle_encode(im, f, s, c);
    benchmark::DoNotOptimize(s.pixels.data());
  }
  set_rates(state, double(f.pixels), 16.0 * double(f.pixels) + double(s.bytes()));
}

void rle_decode_kernel(benchmark::State& state, int side, bool dense) {
  const Image& im = test_image(side, dense);
  const Footprint f = whole(side);
  WorkCounters c;
  const RleStream s = rle_encode(im, f, c);
  Image local = test_image(side, true);
  for (auto _ : state) {
    rle_decode_composite(s, f, local, Depth::ReceivedBehind, c);
    benchmark::DoNotOptimize(local.pixels().data());
    benchmark::ClobberMemory();
  }
  // the stream is read once, the touched local pixels read and written
  set_rates(state, double(f.pixels), double(s.bytes()) + 32.0 * double(s.pixels.size()));
}

// Floats per baseline array: each array at least as large as the last-level cache (this kind of
// machine reports a 508 MiB L3), so copy and triad stream from DRAM, not from cache.
std::int64_t baseline_floats() {
  const long l3 = sysconf(_SC_LEVEL3_CACHE_SIZE);
  const std::int64_t bytes = std::max<std::int64_t>(64 << 20, l3 > 0 ? l3 : 0);
  return bytes / static_cast<std::int64_t>(sizeof(float));
}

void register_all() {
  const std::int64_t big = baseline_floats();
  benchmark::RegisterBenchmark("baseline/copy", baseline_copy)
      ->Arg(big)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("baseline/triad", baseline_triad)
      ->Arg(big)
      ->Unit(benchmark::kMillisecond);
  for (int side : {512, 2048})
    for (bool dense : {true, false}) {
      const std::string tag = fmt::format("{}/{}", side, dense ? "dense" : "sparse");
      benchmark::RegisterBenchmark(("over/" + tag).c_str(), over_kernel, side, dense)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("br/" + tag).c_str(), br_kernel, side, dense, false)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("mbr/" + tag).c_str(), br_kernel, side, dense, true)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("rle_encode/" + tag).c_str(), rle_encode_kernel, side, dense)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("rle_decode/" + tag).c_str(), rle_decode_kernel, side, dense)
          ->Unit(benchmark::kMicrosecond);
    }
}
} // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  register_all();
  sortlast::bench::register_memory_level_benchmarks();
  for (const auto& level : sortlast::bench::memory_levels())
    fmt::print("mem/{}: {} x {} images ({:.1f} MiB each): {}\n", level.name, level.side, level.side,
               double(level.side) * level.side * 16 / 1048576.0, level.why);
  fmt::print("sparse test images: 512^2 {:.1f} % non-blank, 2048^2 {:.1f} % non-blank\n",
             100.0 * double(test_image(512, false).count_nonblank()) / (512.0 * 512.0),
             100.0 * double(test_image(2048, false).count_nonblank()) / (2048.0 * 2048.0));
  sortlast::bench::BandwidthReport report;
  benchmark::RunSpecifiedBenchmarks(&report);
  benchmark::Shutdown();
  return 0;
}
