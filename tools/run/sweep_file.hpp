#pragma once
// A sweep file (TOML): a base scenario and the values to vary, as a grid (the cross product of
// lists, or lists taken together) and/or explicit points. Every point is expanded and checked
// (key, value, and the combination: a method's schedule must allow the point's n, the platform
// must have its nodes) before anything runs; a problem is a ScenarioError naming the sweep
// file, the line and the key.
//
//   [sweep]
//   scenario = "table2.toml"      # relative to the sweep file
//   combine = "product"           # "product" (default) | "zip" (the i-th values together)
//   [grid]                        # keys vary in the order written, the first slowest
//   "network.bandwidth_Bps" = { from = 10e6, to = 10e9, points = 13, scale = "log" }
//   "network.latency_s" = [1e-6, 1e-5, 1e-4, 1e-3]
//   method = ["BS", "BSLMBRC"]
//   "network.bandwidth_Bps,network.backbone_bandwidth_Bps" = [1e8, 1e9]   # tied: same value
//   [[point]]                     # explicit points, after the grid's
//   method = "BSLC"
//   "costs.scan_per_pixel" = 5e-8
//
// Keys: "scenario" (another base scenario file, e.g. one per volume), the scenario's n, method,
// views, screen ([w, h]), model, platform, processors_per_node, noise ("on" | "off"), seeds,
// crosstraffic; any key of the platform file's tables as "network.KEY", "mpi.KEY", "noise.KEY",
// "platform.KEY", "topology.KEY"; cost constants as "costs.NAME". A point runs the base scenario
// with its values: every method and n of the scenario that the point does not set, every view.
#include "tools/run/case_runner.hpp"
#include "tools/study/scenario.hpp"

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortlast::app {

// One point of a sweep, ready to run.
struct SweepPoint {
  std::size_t index = 0;  // 0-based, in the sweep's order
  nlohmann::json values;  // {"key": value} as the sweep file gives them
  Scenario scenario;      // the base scenario with the point's scenario values
  RunOverrides overrides; // the point's platform and cost values
  MachineSpec machine;    // the scenario's machine with them
  bool dag = false;       // model = "dag": the ladder's contention-free task graph, in process
};

struct SweepFile {
  std::string path;
  std::string scenario_path;               // [sweep] scenario (empty: every point names one)
  std::vector<std::string> scenario_files; // every base scenario the points use
  std::vector<std::string> keys;           // in the order written
  std::vector<SweepPoint> points;
  std::string fingerprint; // hash of the sweep and base scenario files' bytes (for resume/merge)
};

SweepFile load_sweep(const std::string& path);

} // namespace sortlast::app
