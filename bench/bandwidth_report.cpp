#include "bandwidth_report.hpp"

#include <fmt/format.h>

namespace sortlast::bench {

void BandwidthReport::ReportRuns(const std::vector<Run>& runs) {
  ConsoleReporter::ReportRuns(runs);
  for (const Run& r : runs) {
    if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
    auto counter = [&](const char* key) {
      const auto it = r.counters.find(key);
      return it == r.counters.end() ? 0.0 : static_cast<double>(it->second);
    };
    rows_.push_back({r.benchmark_name(), counter("bytes_per_second"), counter("items_per_second")});
  }
}

void BandwidthReport::Finalize() {
  ConsoleReporter::Finalize();
  double copy = 0, triad = 0;
  for (const Row& r : rows_) {
    if (r.name.rfind("baseline/copy", 0) == 0) copy = std::max(copy, r.bytes_per_second);
    if (r.name.rfind("baseline/triad", 0) == 0) triad = std::max(triad, r.bytes_per_second);
  }
  if (copy <= 0 || triad <= 0) return; // baselines filtered out: nothing to compare with
  fmt::print("\nMemory bandwidth baseline (this run): copy {:.2f} GB/s, triad {:.2f} GB/s\n",
             copy / 1e9, triad / 1e9);
  fmt::print("{:<44} {:>12} {:>10} {:>10} {:>10}\n", "kernel", "Mpixel/s", "GB/s", "of copy",
             "of triad");
  for (const Row& r : rows_) {
    if (r.name.rfind("baseline/", 0) == 0 || r.bytes_per_second <= 0) continue; // baselines, or no bytes counted
    fmt::print("{:<44} {:>12.1f} {:>10.2f} {:>9.0f}% {:>9.0f}%\n", r.name, r.items_per_second / 1e6,
               r.bytes_per_second / 1e9, 100 * r.bytes_per_second / copy,
               100 * r.bytes_per_second / triad);
  }
}

} // namespace sortlast::bench
