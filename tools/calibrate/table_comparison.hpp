#pragma once
// Our simulated breakdown beside a reference table: per-cell relative error, calibration rows
// and held-out rows reported apart, ranking and the relative gaps between key methods.
#include "tools/study/reference_table.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortlast::app {

// `results`: a run_scenario document; returns {"rows": ..., "held_out": ..., "calibration": ...,
// "ranking": ..., "gaps": ...}.
nlohmann::json compare_with_reference(const nlohmann::json& results, const ReferenceTable& ref);
// The side-by-side text table.
std::string format_comparison(const nlohmann::json& results, const nlohmann::json& comparison,
                              const ReferenceTable& ref);

} // namespace sortlast::app
