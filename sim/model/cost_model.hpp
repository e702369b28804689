#pragma once
// Turns the kernels' work counters into seconds of CPU time. The constants are data: they live
// in a calibration file (platforms/piii-1ghz.toml), with where each value came from.
#include "compositing/counters.hpp"

#include <map>
#include <optional>
#include <string>
#include <utility>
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
  // byte codecs (compositing/codecs/byte_codec_list.def), seconds per uncompressed byte:
  // key_compress_per_byte on the send side (T_cpy), key_decompress_per_byte on the receive side
  // (T_cal). Measured rates scaled to the target CPU, never fitted (no reference row uses a
  // byte codec).
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  double key##_compress_per_byte = 0;                                                              \
  double key##_decompress_per_byte = 0;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC

  // (summed left to right, codecs last: the order fixes the rounding)
  double pack_seconds(const WorkCounters& c) const {
    double s = scan_per_pixel * double(c.scanned) + copy_per_pixel * double(c.copied) +
               run_encode * double(c.runs_encoded);
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  s += key##_compress_per_byte * double(c.key##_compressed);
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
    return s;
  }
  double absorb_seconds(const WorkCounters& c) const {
    double s = over_per_pixel * double(c.composited) + run_decode * double(c.runs_decoded) +
               row_update * double(c.rows_updated);
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  s += key##_decompress_per_byte * double(c.key##_decompressed);
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
    return s;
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
  // [calibration].compute_host: the CPU whose costs these are ("Pentium III 1 GHz (the study's
  // CPU)"); a calibrate-host file's [host].cpu when absent. Empty: not said.
  std::string compute_host;
  // [calibration].platform: the platform the costs were fitted on (empty: not said); a
  // [network_override] is for that platform too.
  std::string platform;
  // [host]: the machine `calibrate-host` measured (cpu, memory, compiler, date; empty: none)
  std::map<std::string, std::string> host;
  // [calibration].codec_costs_source: how the byte codecs' costs were obtained (measured rates,
  // the command that measured them, the rule that scales them to the target CPU)
  std::string codec_costs_source;
  // [bounds]: per fitted cost parameter (cost_parameter_names), the [low, high] in seconds
  // within which `calibrate` may fit it; [calibration].bounds_source says where they come from.
  // A parameter without bounds may take any value >= 0.
  std::map<std::string, std::pair<double, double>> bounds;
  std::string bounds_source;
  // [calibration].at_bound: one line per fitted parameter that ended on a bound (empty: none)
  std::vector<std::string> at_bound;
  // T_all of each reference row predicted by a fit on every other row: (row, paper, predicted)
  struct Prediction {
    std::string row;
    double paper_ms, predicted_ms;
  };
  std::vector<Prediction> leave_one_out;
};

// Throws std::runtime_error naming the file, line and key.
Calibration load_calibration(const std::string& file);

// Names of the fitted cost parameters, in the order used by the fit
// (tools/calibrate/calibration_fit.cpp): the six per-operation costs the study's methods use.
const std::vector<std::string>& cost_parameter_names();
// Names of the byte codecs' costs (zlib_compress_per_byte, ...): read and written with the
// others in [costs], but never fitted; a calibration copies them from its priors.
const std::vector<std::string>& codec_cost_parameter_names();
// Both lists, the fitted ones first: every key of a calibration file's [costs].
const std::vector<std::string>& all_cost_parameter_names();
double& cost_parameter(CostModel& m, const std::string& name); // any of all_cost_parameter_names

} // namespace sortlast::sim
