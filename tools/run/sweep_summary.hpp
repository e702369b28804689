#pragma once
// A sweep's results (the JSON Lines of `sortlast sweep`) summarised over its axes: one row per
// point (its values other than the method, and n), T_all and the parts per method, each
// method's rank in the row, the fastest method, and the crossovers, where the fastest method
// changes between neighbouring values of one axis with the other axes fixed.
#include <map>
#include <string>
#include <vector>

namespace sortlast::app {

struct SweepSummaryRow {
  std::vector<std::string> axis_values; // one per SweepTable::axes, as the sweep file gives them
  std::vector<double> axis_numbers;     // the same as numbers (NaN for a string or a list)
  int n = 0;
  // per method: {cpy, syn, com, cal, fin, all} in ms, means over processors and views
  std::map<std::string, std::vector<double>> parts_ms;
  std::map<std::string, int> rank; // 1: the fastest in the row
  std::string fastest;
};

struct SweepCrossover {
  std::string axis;                 // the axis it is along
  std::string from_value, to_value; // the neighbouring values between which the winner changes
  std::string others; // the other axes' values and n ("network.latency_s=1e-05, n=64")
  std::string from_method, to_method;
};

struct SweepTable {
  std::string file, sweep;
  std::size_t points_in_file = 0, points_declared = 0;
  std::vector<std::string> axes;    // the sweep's keys other than method (and n)
  std::vector<std::string> methods; // in the order the records give them
  std::vector<SweepSummaryRow> rows;
  std::vector<SweepCrossover> crossovers;
  std::vector<std::string> notes; // e.g. a truncated last line that was left out
  std::vector<std::string> pair;  // crossovers of these two methods (empty: of the fastest)
};

// Throws std::runtime_error "FILE:LINE: what was expected" for a file that is not a sweep's
// results; a last line cut short (a killed sweep) is left out with a note.
// `pair` (two method names, or empty): the crossovers are where the faster of the two changes.
SweepTable summarize_sweep(const std::string& jsonl, const std::vector<std::string>& pair = {});
std::string format_summary(const SweepTable& table);
// Long form: one line per (row, method): the axes, n, method, the parts, T_all and the rank.
std::string summary_csv(const SweepTable& table);

} // namespace sortlast::app
