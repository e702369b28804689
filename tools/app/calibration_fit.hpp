#pragma once
// Fits per-operation costs (and optionally network latency and bandwidth) to named rows of a
// reference table, by least squares on the work the kernels do for those rows' methods on the
// scenario's scene. Only the named rows are used: the others stay held out.
#include "reference_table.hpp"
#include "scenario.hpp"
#include "scene.hpp"

#include "cost_model.hpp"
#include "platform.hpp"

#include <string>
#include <vector>

namespace sortlast::app {

struct FitOptions {
  std::vector<std::string> rows;
  bool network = false;
  std::string priors;
  CacheOptions cache;
};

struct FitResult {
  sim::CostModel costs;
  std::optional<sim::NetworkOverride> network;
  // per calibration row: (part, target ms, fitted ms) for the fitted parts
  struct Cell {
    std::string row, part;
    double target_ms, fitted_ms;
  };
  std::vector<Cell> cells;
};

FitResult fit_calibration(const ReferenceTable& ref, const Scenario& scenario,
                          const sim::PlatformSpec& platform, const FitOptions& options);

// Writes the calibration file (TOML, atomically) with the command that produced it.
void write_calibration(const std::string& path, const FitResult& fit, const FitOptions& options,
                       const std::string& command);

} // namespace sortlast::app
