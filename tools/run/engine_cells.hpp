#pragma once
// What the SimGrid engine predicts for some methods at one n, view by view, on a given machine
// (costs and network): the recorded work traces replayed, the way `sortlast run` replays them.
// The calibration evaluates its candidate parameters with it, so that it fits the model that
// predicts. Traces and schedules are loaded once; every evaluation runs all of them in one
// engine in a forked child (SimGrid runs one engine per process).
#include "compositing/schedule.hpp"
#include "sim/model/timeline.hpp"
#include "tools/run/case_runner.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace sortlast::app {

// A case whose work trace is not in the cache (run the scenario first).
struct MissingTrace : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class EngineCells {
public:
  // Loads the traces of `methods` at n on every view of the scenario from the cache; throws
  // MissingTrace naming the first case whose trace is missing.
  EngineCells(const Scenario& scenario, const std::vector<std::string>& methods, int n,
              const CacheOptions& cache);
  ~EngineCells();
  EngineCells(const EngineCells&) = delete;
  EngineCells& operator=(const EngineCells&) = delete;

  const std::vector<std::string>& methods() const { return methods_; }
  int views() const { return views_; }
  const CaseTrace& trace(std::size_t method, int view) const;

  // Per method (in the constructor's order), per view: the breakdown averaged over processors
  // (seconds). Deterministic: noise stays off.
  std::vector<std::vector<sim::Breakdown>> evaluate(const MachineSpec& machine,
                                                    const std::vector<std::size_t>& which) const;

private:
  Scenario scenario_;
  std::vector<std::string> methods_;
  int n_, views_;
  struct Case;
  std::vector<std::vector<Case>> cases_; // [method][view]
};

// The breakdown of views, averaged.
sim::Breakdown mean_breakdown(const std::vector<sim::Breakdown>& views);

} // namespace sortlast::app
