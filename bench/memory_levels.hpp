#pragma once
// Kernel benchmarks at three working-set sizes: resident in L2, resident in L3, and larger than
// any last-level cache this machine reports, so that the DRAM limit is what is measured. Each
// level has its own copy, triad and read baselines on arrays as large as one of its images.
//
// Names: mem/<level>/<kernel>[/<content>], level = L2 | L3 | DRAM, kernel = copy | triad |
// read (baselines) or over | br | mbr | rle_encode | rle_decode (content dense | sparse).
#include <string>
#include <vector>

namespace sortlast::bench {

struct MemoryLevel {
  std::string name; // L2, L3, DRAM
  int side = 0;     // image side: one image is side^2 float RGBA pixels (16 B each)
  std::string why;  // how the size was chosen, with the cache sizes it was chosen from
};

// The three levels for this machine, from the cache sizes sysconf and sysfs report.
std::vector<MemoryLevel> memory_levels();

void register_memory_level_benchmarks();

} // namespace sortlast::bench
