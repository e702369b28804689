#pragma once
// The ladder of models for one scenario: the same prediction at several fidelities, each with
// its error against a reference (the paper's values where given, else the highest-fidelity
// model that ran) and its own measured run time.
#include "reference_table.hpp"
#include "scenario_run.hpp"

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sortlast::app {

// Fastest first; later entries are higher fidelity.
const std::vector<std::string>& ladder_models();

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
