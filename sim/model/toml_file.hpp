#pragma once
// Reading a TOML data file (platforms, calibrations, scenarios, reference tables) with the one
// error format the project uses: "FILE:LINE: what".
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <utility>

namespace sortlast::sim {

// Throws std::runtime_error "FILE: no such <what>" or "FILE:LINE: <parser message>".
toml::table parse_toml_file(const std::string& file, const std::string& what);

// A [low, high] pair of finite numbers with low <= high, each > 0 (or >= 0 with zero_allowed);
// nullopt if `node` is anything else (the caller names the key and what it expected).
std::optional<std::pair<double, double>> read_interval(const toml::node& node, bool zero_allowed);

} // namespace sortlast::sim
