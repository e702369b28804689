#pragma once
// The ladder of models for one scenario: the same prediction at several fidelities, each with
// its error against a reference (the paper's values where given, else the highest-fidelity
// model that ran) and its own measured run time.
#include "sim/analytic/dag_model.hpp"
#include "tools/run/scenario_run.hpp"
#include "tools/study/case_result.hpp"
#include "tools/study/reference_table.hpp"

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sortlast::app {

struct LadderContext; // what a rung's prediction reads (accuracy.cpp)

// One (method, n) as a rung predicts it, and its error against the reference.
struct LadderCase {
  std::string method;
  int n = 0;
  BreakdownMs breakdown_ms;
  double wall_s = 0; // this case's own prediction time
  // the dag rung's critical path of view 0: which processors and stages set T_all
  std::optional<std::vector<sim::CriticalStep>> critical_path_view0;
  double error_vs_reference = 0; // T_all / reference - 1 (NaN: no reference)
  std::string reference;         // "paper", or the rung it is measured against
};

// One rung's output: one case per (method, n), or no cases and a status saying why.
struct LadderPrediction {
  std::vector<LadderCase> cases;
  std::string status;
};

// One rung of the ladder: its name (as --models takes it), what it computes, and the function
// that predicts every case of the scenario with it.
struct LadderModel {
  std::string name;
  std::string description;
  std::function<LadderPrediction(const LadderContext&)> predict;
};

// The registry of the ladder, fastest first; later entries are higher fidelity.
const std::vector<LadderModel>& ladder();
// The names of ladder(), in its order.
const std::vector<std::string>& ladder_models();
// The rung called `name`; std::invalid_argument naming the ladder if there is none.
const LadderModel& ladder_model(const std::string& name);

struct AccuracyOptions {
  RunOptions run;
  std::vector<std::string> models; // default: the whole ladder
  std::optional<ReferenceTable> reference;
  std::vector<int> fig11_n{2, 4, 8, 16, 32, 64};
  std::string fig11_method = "BSLMBRC";
};

// One rung's row of the report.
struct LadderRow {
  std::string model;
  LadderPrediction prediction;
  double wall_s = 0;
  double mean_abs_error = 0; // over the cases with a reference (NaN: none)
  // ns-3 only, beside CM02: the worst ratio of T_all either way, and whether it is within 3 x
  std::optional<double> ratio_to_cm02_worst;
  std::optional<bool> credible;
};

// Fig. 11: pixels sent per processor, measured in the kernels and by the closed forms.
struct Fig11Point {
  int n = 0;
  std::string method;
  double nonblank_final = 0, nonblank_p0_mean = 0, nall_measured = 0, bytes_measured = 0;
  double nall_takeuchi_p0_model = 0, nall_takeuchi_p0_measured = 0, nall_ma = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Fig11Point, n, method, nonblank_final, nonblank_p0_mean,
                                   nall_measured, bytes_measured, nall_takeuchi_p0_model,
                                   nall_takeuchi_p0_measured, nall_ma)

struct AccuracyReport {
  std::string scenario, platform, calibration_file;
  std::string reference; // the reference table's file (empty: errors against the best rung)
  std::vector<LadderRow> models;
  std::vector<Fig11Point> fig11;
  std::string machine;               // machine_line: what was simulated
  std::vector<std::string> warnings; // the machine's (case_setup.hpp)
};
// {"scenario", "code_version", "platform", "calibration_file", "reference", "models": [{"model",
//  "cases", "status", "wall_s", "mean_abs_error", ...}], "fig11": [...]}.
nlohmann::json to_json(const AccuracyReport& report);

AccuracyReport run_accuracy(const Scenario& scenario, const AccuracyOptions& options);
std::string format_accuracy(const AccuracyReport& report);

} // namespace sortlast::app
