// sortlast-bench: throughput of the compositing kernels at 512^2 and 2048^2, dense and sparse,
// with copy and triad memory-bandwidth baselines measured in the same run.
//
// Bytes counted per kernel are the bytes it must move at least (16 B per pixel read or
// written), so "fraction of bandwidth" says how close a kernel runs to the memory system.
#include "bench/bandwidth_report.hpp"
#include "bench/memory_levels.hpp"

#include "compositing/image.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

using namespace sortlast;

namespace {

// Floats per baseline array: each array at least as large as the last-level cache (this kind of
// machine reports a 508 MiB L3), so copy and triad stream from DRAM, not from cache.
std::int64_t baseline_floats() {
  const long l3 = sysconf(_SC_LEVEL3_CACHE_SIZE);
  const std::int64_t bytes = std::max<std::int64_t>(64 << 20, l3 > 0 ? l3 : 0);
  return bytes / static_cast<std::int64_t>(sizeof(float));
}

void register_all() {
  const std::int64_t big = baseline_floats();
  benchmark::RegisterBenchmark("baseline/copy", sortlast::bench::copy_baseline, big)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("baseline/triad", sortlast::bench::triad_baseline, big)
      ->Unit(benchmark::kMillisecond);
  // the kernels at 512^2 and 2048^2 under their historical names (kernel/side/content: the
  // calibration files' commands filter on over/512/dense and br/512/dense)
  for (int side : {512, 2048})
    sortlast::bench::register_kernels(
        side,
        [side](const std::string& k, const std::string& c) {
          return fmt::format("{}/{}/{}", k, side, c);
        },
        benchmark::kMicrosecond, 0);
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
             100.0 * double(sortlast::bench::kernel_image(512, false).count_nonblank()) /
                 (512.0 * 512.0),
             100.0 * double(sortlast::bench::kernel_image(2048, false).count_nonblank()) /
                 (2048.0 * 2048.0));
  sortlast::bench::BandwidthReport report;
  benchmark::RunSpecifiedBenchmarks(&report);
  benchmark::Shutdown();
  return 0;
}
