// Kernels at L2-, L3- and DRAM-sized working sets (memory_levels.hpp).
//
// Bytes counted per kernel are the bytes it must move at least (16 B per pixel read or
// written), as in kernels_bench.cpp, so a kernel's GB/s over the same level's triad (or, for
// the scans, its plain read) says how close it runs to that level of the memory system.
#include "bench/memory_levels.hpp"

#include "compositing/bounding.hpp"
#include "compositing/codecs/rle.hpp"
#include "compositing/footprint.hpp"
#include "compositing/over.hpp"
#include "compositing/synthetic.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <memory>
#include <unistd.h>

namespace sortlast::bench {
namespace {

constexpr std::int64_t kPixelBytes = 16;

// A cache size from sysfs (cpu0, "32768K"), 0 when absent.
std::int64_t sysfs_cache_bytes(int level) {
  for (int index = 0; index < 8; ++index) {
    const std::string dir = fmt::format("/sys/devices/system/cpu/cpu0/cache/index{}/", index);
    std::ifstream lv(dir + "level"), ty(dir + "type"), sz(dir + "size");
    int l = 0;
    std::string type, size;
    if (!(lv >> l) || !(ty >> type) || !(sz >> size)) continue;
    if (l != level || type == "Instruction" || size.empty()) continue;
    std::int64_t v = std::atoll(size.c_str());
    if (size.back() == 'K') v <<= 10;
    if (size.back() == 'M') v <<= 20;
    return v;
  }
  return 0;
}

std::int64_t sysconf_bytes(int name) {
  const long v = sysconf(name);
  return v > 0 ? v : 0;
}

// The largest side (a multiple of 8) whose image holds at most `bytes`.
int side_for(std::int64_t bytes) {
  const auto side = static_cast<int>(std::sqrt(double(bytes) / double(kPixelBytes)));
  return std::max(8, side / 8 * 8);
}

std::string mib(std::int64_t bytes) {
  return fmt::format("{:.1f} MiB", double(bytes) / 1048576.0);
}

void set_rates(benchmark::State& state, double pixels, double bytes) {
  state.SetItemsProcessed(static_cast<std::int64_t>(pixels) * state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}

std::size_t floats_of(int side) {
  return std::size_t(side) * std::size_t(side) * 4;
}

// A plain read: OR of every 32-bit word (an integer reduction, so GCC vectorises it without
// reassociating floats), the baseline a scan that only reads is held to.
void read_baseline(benchmark::State& state, int side) {
  const std::size_t n = floats_of(side);
  std::vector<std::uint32_t> a(n, 1u);
  for (auto _ : state) {
    std::uint32_t acc = 0;
    for (std::size_t i = 0; i < n; ++i)
      acc |= a[i];
    benchmark::DoNotOptimize(acc);
    benchmark::ClobberMemory(); // the array may have changed: read it again
  }
  set_rates(state, 0, sizeof(std::uint32_t) * double(n));
}

void over_at(benchmark::State& state, int side, bool dense) {
  const Image& front = kernel_image(side, dense);
  Image back = kernel_image(side, true);
  for (auto _ : state) {
    composite_span<Depth::ReceivedInFront>(back.pixels().data(), front.pixels().data(),
                                           back.area());
    benchmark::DoNotOptimize(back.pixels().data());
    benchmark::ClobberMemory();
  }
  set_rates(state, double(back.area()), 3.0 * kPixelBytes * double(back.area())); // read 2, write 1
}

void scan_at(benchmark::State& state, int side, bool dense, bool multiple) {
  const Image& im = kernel_image(side, dense);
  WorkCounters c;
  for (auto _ : state) {
    c = {};
    if (multiple)
      benchmark::DoNotOptimize(compute_mbr(im, Region::whole(side, side), c));
    else
      benchmark::DoNotOptimize(compute_br(im, Region::whole(side, side), c));
  }
  set_rates(state, double(im.area()), kPixelBytes * double(c.scanned)); // pixels examined
  state.counters["scanned_fraction"] = double(c.scanned) / double(im.area());
}

Footprint whole(int side) {
  return make_footprint(Region::whole(side, side), RectMode::None, Rect{}, RowSpans(side));
}

void rle_encode_at(benchmark::State& state, int side, bool dense) {
  const Image& im = kernel_image(side, dense);
  const Footprint f = whole(side);
  WorkCounters c;
  RleStream s;             // a long-lived send buffer, as an implementation keeps one
  rle_encode(im, f, s, c); // grown once before the timing: steady state, not first-touch faults
  for (auto _ : state) {
    rle_encode(im, f, s, c);
    benchmark::DoNotOptimize(s.pixels.data());
  }
  set_rates(state, double(f.pixels), kPixelBytes * double(f.pixels) + double(s.bytes()));
}

// A fresh stream per call, as the compositor encodes each message (compositor.cpp): the buffer
// grows by doubling and its pages are faulted in every time.
void rle_encode_fresh_at(benchmark::State& state, int side, bool dense) {
  const Image& im = kernel_image(side, dense);
  const Footprint f = whole(side);
  WorkCounters c;
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    const RleStream s = rle_encode(im, f, c);
    bytes = s.bytes();
    benchmark::DoNotOptimize(s.pixels.data());
  }
  set_rates(state, double(f.pixels), kPixelBytes * double(f.pixels) + double(bytes));
}

void rle_decode_at(benchmark::State& state, int side, bool dense) {
  const Image& im = kernel_image(side, dense);
  const Footprint f = whole(side);
  WorkCounters c;
  const RleStream s = rle_encode(im, f, c);
  Image local = kernel_image(side, true);
  for (auto _ : state) {
    rle_decode_composite(s, f, local, Depth::ReceivedBehind, c);
    benchmark::DoNotOptimize(local.pixels().data());
    benchmark::ClobberMemory();
  }
  // the stream read once, the touched local pixels read and written
  set_rates(state, double(f.pixels),
            double(s.bytes()) + 2.0 * kPixelBytes * double(s.pixels.size()));
}

} // namespace

void copy_baseline(benchmark::State& state, std::size_t n) {
  std::vector<float> a(n, 1.0f), b(n, 2.0f);
  for (auto _ : state) {
    std::copy(b.begin(), b.end(), a.begin());
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  set_rates(state, 0, 2.0 * sizeof(float) * double(n)); // read b, write a
}

void triad_baseline(benchmark::State& state, std::size_t n) {
  std::vector<float> a(n, 0.0f), b(n, 1.0f), c(n, 2.0f);
  const float s = 3.0f;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i)
      a[i] = b[i] + s * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  set_rates(state, 0, 3.0 * sizeof(float) * double(n)); // read b and c, write a
}

// Built once per (side, content) and kept: the DRAM pair is 2 GiB.
const Image& kernel_image(int side, bool dense) {
  static std::map<std::pair<int, bool>, std::unique_ptr<Image>> cache;
  auto& slot = cache[{side, dense}];
  if (!slot)
    slot = std::make_unique<Image>(dense ? random_sparse(side, side, 1.0, 7)
                                         : random_blob_scene(side, side, 1, 7)[0]);
  return *slot;
}

std::vector<MemoryLevel> memory_levels() {
  const std::int64_t l2_sysfs = sysfs_cache_bytes(2),
                     l2_sysconf = sysconf_bytes(_SC_LEVEL2_CACHE_SIZE);
  const std::int64_t l2 =
      std::min(l2_sysfs > 0 ? l2_sysfs : l2_sysconf, l2_sysconf > 0 ? l2_sysconf : l2_sysfs);
  const std::int64_t l3_sysfs = sysfs_cache_bytes(3),
                     l3_sysconf = sysconf_bytes(_SC_LEVEL3_CACHE_SIZE);
  // Resident levels use the smaller report (a hypervisor can inflate one of them), DRAM the
  // larger one, so each is what it says whichever report is right.
  const std::int64_t l3_small =
      std::min(l3_sysfs > 0 ? l3_sysfs : l3_sysconf, l3_sysconf > 0 ? l3_sysconf : l3_sysfs);
  const std::int64_t l3_large = std::max(l3_sysfs, l3_sysconf);
  const std::int64_t l2_bytes = l2 > 0 ? l2 : 256 << 10;
  const std::int64_t l3_bytes = l3_small > 0 ? l3_small : 8 << 20;
  // A kernel touches up to three image-sized arrays (triad; over reads two, writes one): one
  // image a quarter of the cache keeps them resident.
  std::vector<MemoryLevel> levels;
  levels.push_back(
      {"L2", side_for(l2_bytes / 4), fmt::format("a quarter of L2 ({} per core)", mib(l2_bytes))});
  levels.push_back({"L3", side_for(l3_bytes / 4),
                    fmt::format("a quarter of L3 ({}, the smaller of sysfs {} and sysconf {})",
                                mib(l3_bytes), mib(l3_sysfs), mib(l3_sysconf))});
  // At least 1 GiB a image (8192^2) and four times the largest L3 reported.
  int dram = 8192;
  while (std::int64_t(dram) * dram * kPixelBytes < 4 * l3_large && dram < kMaxImageSide)
    dram *= 2; // (an image is at most kMaxImageSide a side: 4 GiB)
  levels.push_back({"DRAM", dram,
                    fmt::format("1 GiB an image or more, at least 4 x the largest L3 reported "
                                "({})",
                                mib(l3_large))});
  return levels;
}

void register_kernels(int side, const KernelName& name, benchmark::TimeUnit unit, double min_time) {
  auto add = [&](const std::string& kernel, bool dense, auto fn, auto... args) {
    auto* b = benchmark::RegisterBenchmark(name(kernel, dense ? "dense" : "sparse").c_str(), fn,
                                           side, dense, args...)
                  ->Unit(unit);
    if (min_time > 0) b->MinTime(min_time);
  };
  for (bool dense : {true, false}) {
    add("over", dense, over_at);
    add("br", dense, scan_at, false);
    add("mbr", dense, scan_at, true);
    add("rle_encode", dense, rle_encode_at);
    add("rle_encode_fresh", dense, rle_encode_fresh_at);
    add("rle_decode", dense, rle_decode_at);
  }
}

void register_memory_level_benchmarks() {
  for (const MemoryLevel& level : memory_levels()) {
    const int side = level.side;
    const std::string p = "mem/" + level.name + "/";
    // Few iterations at DRAM size: each one moves gigabytes.
    const double min_time = level.name == "DRAM" ? 1.0 : 0.3;
    // each baseline array as large as one image of the level
    benchmark::RegisterBenchmark((p + "copy").c_str(), copy_baseline, floats_of(side))
        ->Unit(benchmark::kMillisecond)
        ->MinTime(min_time);
    benchmark::RegisterBenchmark((p + "triad").c_str(), triad_baseline, floats_of(side))
        ->Unit(benchmark::kMillisecond)
        ->MinTime(min_time);
    benchmark::RegisterBenchmark((p + "read").c_str(), read_baseline, side)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(min_time);
    register_kernels(
        side, [&p](const std::string& k, const std::string& c) { return p + k + "/" + c; },
        benchmark::kMillisecond, min_time);
  }
}

} // namespace sortlast::bench
