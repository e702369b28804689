#pragma once
// Reading a TOML data file (platforms, calibrations, scenarios, reference tables) with the one
// error format the project uses: "FILE:LINE: what".
#include <string>
#include <toml++/toml.h>

namespace sortlast::sim {

// Throws std::runtime_error "FILE: no such <what>" or "FILE:LINE: <parser message>".
toml::table parse_toml_file(const std::string& file, const std::string& what);

} // namespace sortlast::sim
