#pragma once
// A phase of the work that can take seconds (building a volume, rendering a view): on a
// terminal, one rewritten stderr line with the phase, its percent and ETA, fed by the kernels'
// parallel loops (kernels/scene/parallel.hpp); elsewhere (a pipe, a log, CI) nothing.
#include <chrono>
#include <mutex>
#include <string>

namespace sortlast::app {

class ProgressLine {
public:
  explicit ProgressLine(std::string phase);
  ~ProgressLine(); // clears the line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

private:
  void report(int done, int count);
  std::string phase_;
  bool active_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point t0_, last_;
};

} // namespace sortlast::app
