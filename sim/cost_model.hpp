#pragma once
// Turns the kernels' work counters into seconds of CPU time. The constants are data: they live
// in a calibration file (platforms/piii-1ghz.toml), with where each value came from.
#include "counters.hpp"

#include <optional>
#include <string>
#include <vector>

namespace sortlast::sim {

struct CostModel {
  // seconds per unit, send side (T_cpy)
  double scan_per_pixel = 0;
  double copy_per_pixel = 0;
  double run_encode = 0;
  // seconds per unit, receive side (T_cal)
  double over_per_pixel = 0;
  double run_decode = 0;
  double row_update = 0;

  double pack_seconds(const WorkCounters& c) const {
    return scan_per_pixel * double(c.scanned) + copy_per_pixel * double(c.copied) +
           run_encode * double(c.runs_encoded);
  }
  double absorb_seconds(const WorkCounters& c) const {
    return over_per_pixel * double(c.composited) + run_decode * double(c.runs_decoded) +
           row_update * double(c.rows_updated);
  }
};

// Network values a calibration may override in its platform (written by `calibrate --network`).
struct NetworkOverride {
  std::string platform; // the platform the values were fitted for: applied to it alone
  double latency_s = 0;
  double bandwidth_Bps = 0;
};

struct Calibration {
  std::string file;
  CostModel costs;
  std::optional<NetworkOverride> network;
  std::vector<std::string> rows; // reference rows the values were fitted to (empty: not fitted)
  std::string command;           // the command that produced the file
  // T_all of each reference row predicted by a fit on every other row: (row, paper, predicted)
  struct Prediction {
    std::string row;
    double paper_ms, predicted_ms;
  };
  std::vector<Prediction> leave_one_out;
};

// Throws std::runtime_error naming the file, line and key.
Calibration load_calibration(const std::string& file);

// Names of the cost parameters, in the order used by the fit.
const std::vector<std::string>& cost_parameter_names();
double& cost_parameter(CostModel& m, const std::string& name);

} // namespace sortlast::sim
