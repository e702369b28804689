#pragma once
// A console reporter that also remembers every run's bytes/s and, at the end, prints each
// kernel's throughput as a fraction of the memory-bandwidth baselines measured in the same run
// (benchmarks whose names start with "baseline/").
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace sortlast::bench {

class BandwidthReport : public benchmark::ConsoleReporter {
public:
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override;

private:
  void print_levels() const;
  struct Row {
    std::string name;
    double bytes_per_second;
    double items_per_second;
  };
  std::vector<Row> rows_;
};

} // namespace sortlast::bench
