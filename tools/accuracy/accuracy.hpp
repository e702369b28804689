#pragma once
// The ladder of models for one scenario: the same prediction at several fidelities, each with
// its error against a reference (the paper's values where given, else the highest-fidelity
// model that ran) and its own measured run time.
#include "tools/run/scenario_run.hpp"
#include "tools/study/reference_table.hpp"

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sortlast::app {

struct LadderContext; // what a rung's prediction reads (accuracy.cpp)

// One rung's output: per (method, n) {"method", "n", "breakdown_ms", "wall_s"} (and possibly
// "critical_path_view0"), or no cases and a status saying why.
struct LadderPrediction {
  nlohmann::json cases = nlohmann::json::array();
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

nlohmann::json run_accuracy(const Scenario& scenario, const AccuracyOptions& options);
std::string format_accuracy(const nlohmann::json& accuracy);

} // namespace sortlast::app
