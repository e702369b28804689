#pragma once
// `sortlast calibrate-host`: the per-operation compute costs of the machine it runs on, measured
// with the real kernels on a scenario's real subimages, never fitted to a compositing run's
// breakdown. Every binary-swap variant (raw, BR, MBR, RLE, zlib, LZ4) composites the scene in
// process (run_in_process), with each processor's pack and absorb timed; per case, the summed
// wall time of the send side and of the receive side are regressed (non-negative least squares)
// on the summed work counters the cost model charges:
//   pack   = scan * scanned + copy * copied + run_encode * runs + zlib_c * bytes + lz4_c * bytes
//            + per_call * packs
//   absorb = over * composited + run_decode * runs + row_update * rows + zlib_d * bytes
//            + lz4_d * bytes + per_call * absorbs
// The per-call terms take up what no counter explains (allocation, dispatch): the cost model
// does not charge them, so they are reported, not used. Each repetition is one fit; the file
// holds the median and the [min, max] over repetitions, and the machine's description.
#include "sim/model/cost_model.hpp"

#include <map>
#include <string>
#include <vector>

namespace sortlast::app {

struct HostCalibrationOptions {
  std::string scenario; // its scene and views (its n that binary swap accepts)
  std::vector<int> n;   // default: the scenario's powers of two
  int repetitions = 5;
  std::string cache_dir; // subimage cache ("" : the default)
};

struct HostCostEstimate {
  std::string name; // a cost_model parameter, or pack_per_call_s / absorb_per_call_s
  double median = 0, low = 0, high = 0; // seconds, over repetitions
};

struct HostCalibration {
  std::vector<HostCostEstimate> costs;     // every CostModel parameter, then the per-call terms
  std::map<std::string, std::string> host; // cpu, cores, memory, kernel, compiler, date, ...
  std::vector<std::string> methods;
  std::vector<int> n;
  int views = 0, repetitions = 0, cases = 0;
  double rms_relative_residual = 0; // of the median fit's rows, pack and absorb together
  sim::CostModel median_costs() const;
};

HostCalibration calibrate_host(const HostCalibrationOptions& options);

// The calibration file (`[calibration]`, `[host]`, `[repetitions]`, `[costs]`), written
// atomically; load_calibration reads it like any other.
void write_host_calibration(const std::string& path, const HostCalibration& c,
                            const std::string& command);

// This machine: CPU model, logical CPUs, memory, kernel, compiler and build type.
std::map<std::string, std::string> describe_this_host();

} // namespace sortlast::app
