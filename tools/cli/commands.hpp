#pragma once
// Each subcommand lives in its own file and registers itself on the top-level CLI11 app.
#include <CLI/CLI.hpp>

namespace sortlast::cli {

void register_demo(CLI::App& app);

} // namespace sortlast::cli
