#pragma once
// Our simulated breakdown beside a reference table: per-cell relative error, calibration rows
// and held-out rows reported apart, ranking and the relative gaps between key methods.
#include "tools/run/scenario_run.hpp"
#include "tools/study/case_result.hpp"
#include "tools/study/reference_table.hpp"

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortlast::app {

// One method: ours, the paper's, and ours / paper - 1 (0 where the paper's cell is 0).
struct ComparisonRow {
  std::string method;
  bool calibration = false; // a row the calibration was fitted to (the others are held out)
  BreakdownMs ours_ms, paper_ms, relative_error;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ComparisonRow, method, calibration, ours_ms, paper_ms,
                                   relative_error)
// |relative error| over a set of rows, per breakdown part.
struct ErrorSummary {
  struct Part {
    double mean_abs = 0, max_abs = 0;
    int rows = 0;
  };
  std::array<Part, kBreakdownPartCount> parts;
  const Part& all() const { return parts[kAllPart]; }
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ErrorSummary::Part, mean_abs, max_abs, rows)
struct Ranking {
  std::vector<std::string> ours, paper; // by T_all, slowest first
  int concordant_pairs = 0, pairs = 0;  // pairs in the same order in both (Kendall)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Ranking, ours, paper, concordant_pairs, pairs)
// The relative change of T_all from one method to another, ours and the paper's (NaN: absent).
struct MethodGap {
  std::string from, to;
  double ours = 0, paper = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MethodGap, from, to, ours, paper)
struct TableComparison {
  std::vector<ComparisonRow> rows; // in the reference's order
  ErrorSummary held_out, calibration;
  // the calibration's own cross-validation (each row's T_all from a fit on all the others)
  ErrorSummary::Part leave_one_out;
  Ranking ranking;
  std::vector<MethodGap> gaps;
};
// {"rows": [{"method", "calibration", "ours_ms", "paper_ms", "relative_error"}], "held_out",
//  "calibration": {PART: {"mean_abs", "max_abs", "rows"}}, "leave_one_out", "ranking", "gaps"}.
nlohmann::json to_json(const TableComparison& comparison);

TableComparison compare_with_reference(const ScenarioResults& results, const ReferenceTable& ref);
// The side-by-side text table.
std::string format_comparison(const ScenarioResults& results, const TableComparison& comparison,
                              const ReferenceTable& ref);

} // namespace sortlast::app
