#include "bench/bandwidth_report.hpp"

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
    // the registered name, without suffixes such as /min_time:1.000
    rows_.push_back(
        {r.run_name.function_name, counter("bytes_per_second"), counter("items_per_second")});
  }
}

void BandwidthReport::Finalize() {
  ConsoleReporter::Finalize();
  double copy = 0, triad = 0;
  for (const Row& r : rows_) {
    if (r.name.rfind("baseline/copy", 0) == 0) copy = std::max(copy, r.bytes_per_second);
    if (r.name.rfind("baseline/triad", 0) == 0) triad = std::max(triad, r.bytes_per_second);
  }
  print_levels();
  if (copy <= 0 || triad <= 0) return; // baselines filtered out: nothing to compare with
  fmt::print("\nMemory bandwidth baseline (this run): copy {:.2f} GB/s, triad {:.2f} GB/s\n",
             copy / 1e9, triad / 1e9);
  fmt::print("{:<44} {:>12} {:>10} {:>10} {:>10}\n", "kernel", "Mpixel/s", "GB/s", "of copy",
             "of triad");
  for (const Row& r : rows_) {
    if (r.name.rfind("baseline/", 0) == 0 || r.name.rfind("mem/", 0) == 0 ||
        r.bytes_per_second <= 0)
      continue; // baselines, the per-level table's rows, or no bytes counted
    fmt::print("{:<44} {:>12.1f} {:>10.2f} {:>9.0f}% {:>9.0f}%\n", r.name, r.items_per_second / 1e6,
               r.bytes_per_second / 1e9, 100 * r.bytes_per_second / copy,
               100 * r.bytes_per_second / triad);
  }
}

// mem/<level>/...: each kernel against its own level's triad and read (memory_levels.hpp), with
// the targets on the DRAM level: over and RLE >= 60 % of triad, scans >= 80 % of read.
void BandwidthReport::print_levels() const {
  for (const char* level : {"L2", "L3", "DRAM"}) {
    const std::string prefix = fmt::format("mem/{}/", level);
    auto rate = [&](const std::string& kernel) {
      for (const Row& r : rows_)
        if (r.name == prefix + kernel) return r.bytes_per_second;
      return 0.0;
    };
    const double triad = rate("triad"), read = rate("read"), copy = rate("copy");
    if (triad <= 0 || read <= 0) continue;
    fmt::print("\n{} working set: copy {:.2f} GB/s, triad {:.2f} GB/s, read {:.2f} GB/s\n", level,
               copy / 1e9, triad / 1e9, read / 1e9);
    fmt::print("{:<30} {:>10} {:>10} {:>10} {:>10} {:>8}\n", "kernel", "Mpixel/s", "GB/s",
               "of triad", "of read", "target");
    for (const Row& r : rows_) {
      if (r.name.rfind(prefix, 0) != 0) continue;
      const std::string kernel = r.name.substr(prefix.size());
      if (kernel == "copy" || kernel == "triad" || kernel == "read") continue;
      const bool scan = kernel.rfind("br/", 0) == 0 || kernel.rfind("mbr/", 0) == 0;
      const double of_triad = r.bytes_per_second / triad, of_read = r.bytes_per_second / read;
      std::string target = "-";
      if (std::string(level) == "DRAM" && scan && r.name.find("/dense") != std::string::npos)
        target = "n/a"; // two pixels a row examined: latency, not a streaming scan
      else if (std::string(level) == "DRAM")
        target = scan ? (of_read >= 0.8 ? "met" : "MISSED") : (of_triad >= 0.6 ? "met" : "MISSED");
      fmt::print("{:<30} {:>10.1f} {:>10.2f} {:>9.0f}% {:>9.0f}% {:>8}\n", kernel,
                 r.items_per_second / 1e6, r.bytes_per_second / 1e9, 100 * of_triad, 100 * of_read,
                 target);
    }
  }
}

} // namespace sortlast::bench
