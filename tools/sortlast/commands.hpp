#pragma once
// Each subcommand lives in its own file (commands/) and registers itself on the top-level CLI11
// app; command_list.def lists them.
#include <CLI/CLI.hpp>

namespace sortlast::cli {

// one per line of command_list.def, each defined in commands/<name>_command.cpp
#define SORTLAST_COMMAND(name) void register_##name(CLI::App& app);
#include "tools/sortlast/command_list.def"
#undef SORTLAST_COMMAND

// `sortlast check` found an expectation that does not hold: it has printed the lines; main exits 1
// with nothing more.
struct CheckFailed {};
// A child (tools/plot.py) failed and has printed its one line: main exits 1 with nothing more.
struct ChildReported {};

// Rejects values that are not 2^s (binary swap needs them), at parse time, so misuse exits 2.
CLI::Validator power_of_two();
// A view index, 0 .. INT_MAX (CLI::NonNegativeNumber would print its range up to DBL_MAX).
CLI::Validator view_index();
// Rejects names that are not one of the methods (kernels/compositing/method.hpp), at parse time.
CLI::Validator method_name();

} // namespace sortlast::cli
