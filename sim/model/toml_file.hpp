#pragma once
// Reading a TOML data file (platforms, calibrations, scenarios, reference tables) with the one
// error format the project uses: "FILE:LINE: what".
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

namespace sortlast::sim {

// Throws std::runtime_error "FILE: no such <what>" or "FILE:LINE: <parser message>".
toml::table parse_toml_file(const std::string& file, const std::string& what);

// A [low, high] pair of finite numbers with low <= high, each > 0 (or >= 0 with zero_allowed);
// nullopt if `node` is anything else (the caller names the key and what it expected).
std::optional<std::pair<double, double>> read_interval(const toml::node& node, bool zero_allowed);

// The key readers platform and topology files share; each throws std::runtime_error
// "FILE:LINE: SECTION.KEY: ..." (a key patched in by a sweep, which has no line, is named
// "FILE: SECTION.KEY: ...").
// A positive finite number; 0 when absent and not required.
double positive(const toml::table& t, const std::string& file, const char* section, const char* key,
                bool required = true);
// Refuses any key of `t` not in `known` (section "(top)": the file's top level).
void reject_unknown(const toml::table& t, const std::string& file, const char* section,
                    const std::vector<std::string>& known);
// The line of `key` in `t`, or of `t` itself where the key is absent.
int line_of(const toml::table& t, const char* key);

} // namespace sortlast::sim
