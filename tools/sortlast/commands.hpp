#pragma once
// Each subcommand lives in its own file and registers itself on the top-level CLI11 app.
#include <CLI/CLI.hpp>

namespace sortlast::cli {

void register_demo(CLI::App& app);
void register_render(CLI::App& app);
void register_sparsity(CLI::App& app);
void register_case(CLI::App& app);
void register_run(CLI::App& app);
void register_table2(CLI::App& app);
void register_calibrate(CLI::App& app);
void register_accuracy(CLI::App& app);
void register_timeline(CLI::App& app);
void register_sweep(CLI::App& app);
void register_merge(CLI::App& app);
void register_list(CLI::App& app);
void register_platform_xml(CLI::App& app);

// Rejects values that are not 2^s (binary swap needs them), at parse time, so misuse exits 2.
CLI::Validator power_of_two();
// A view index, 0 .. INT_MAX (CLI::NonNegativeNumber would print its range up to DBL_MAX).
CLI::Validator view_index();
// Rejects names that are not one of the methods (kernels/compositing/method.hpp), at parse time.
CLI::Validator method_name();

} // namespace sortlast::cli
