#pragma once
// Kernel benchmarks at three working-set sizes: resident in L2, resident in L3, and larger than
// any last-level cache this machine reports, so that the DRAM limit is what is measured. Each
// level has its own copy, triad and read baselines on arrays as large as one of its images.
//
// Names: mem/<level>/<kernel>[/<content>], level = L2 | L3 | DRAM, kernel = copy | triad |
// read (baselines) or over | br | mbr | rle_encode | rle_decode (content dense | sparse).
#include <benchmark/benchmark.h>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace sortlast {
class Image;
}

namespace sortlast::bench {

// The kernels' test image of a side (built once, kept): dense is non-blank everywhere, sparse
// one subimage of the random-blob scene (a few filled ellipses, mostly blank screen).
const Image& kernel_image(int side, bool dense);

struct MemoryLevel {
  std::string name; // L2, L3, DRAM
  int side = 0;     // image side: one image is side^2 float RGBA pixels (16 B each)
  std::string why;  // how the size was chosen, with the cache sizes it was chosen from
};

// The three levels for this machine, from the cache sizes sysconf and sysfs report.
std::vector<MemoryLevel> memory_levels();

void register_memory_level_benchmarks();

// Bandwidth baselines on arrays of `floats` floats: copy (8 B an element counted) and triad
// a = b + s c (12 B); bytes counted are read plus written, without write-allocate reads.
void copy_baseline(benchmark::State& state, std::size_t floats);
void triad_baseline(benchmark::State& state, std::size_t floats);

// The compositing kernels on side x side images, dense and sparse, each registered under
// name(kernel, content): kernel over | br | mbr | rle_encode | rle_encode_fresh | rle_decode,
// content dense | sparse. min_time 0: Google Benchmark's default.
using KernelName = std::function<std::string(const std::string&, const std::string&)>;
void register_kernels(int side, const KernelName& name, benchmark::TimeUnit unit, double min_time);

} // namespace sortlast::bench
