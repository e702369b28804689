// `sortlast accuracy SCENARIO.toml`: every case under each model of the ladder, with errors
// and the models' own run times.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"

#include "tools/accuracy/accuracy.hpp"
#include "tools/store/atomic_file.hpp"

#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct AccuracyCommandOptions {
  std::string scenario, out, reference;
  app::AccuracyOptions accuracy;
};
} // namespace

void register_accuracy(CLI::App& app) {
  auto o = std::make_shared<AccuracyCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "accuracy", "Run a scenario under each model of the ladder: error against run time");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  cmd->add_option("--models", o->accuracy.models,
                  "comma-separated subset of the ladder (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(app::ladder_models()));
  cmd->add_option("--reference", o->reference,
                  "reference table (errors against the paper where it has the case)");
  cmd->add_option("--out", o->out, "write the accuracy report as JSON");
  cmd->add_option("--fig11-n", o->accuracy.fig11_n, "processor counts for Fig. 11")
      ->delimiter(',')
      ->check(power_of_two());
  cmd->add_option("--fig11-method", o->accuracy.fig11_method,
                  "method whose traffic Fig. 11 measures")
      ->capture_default_str();
  add_run_options(cmd, o->accuracy.run);
  cmd->callback([o] {
    const app::Scenario sc = app::load_scenario(o->scenario);
    app::AccuracyOptions a = o->accuracy;
    // the paper's values where the scenario (or --reference) names them
    // (a scenario's reference is for its own platform: not used when --platform changes it)
    const bool same_machine = o->accuracy.run.overrides.platform.empty();
    const std::string reference = !o->reference.empty() ? o->reference
                                  : same_machine        ? sc.run.reference
                                                        : std::string();
    if (!reference.empty()) {
      a.reference = app::load_reference(reference);
      app::check_reference_scenario(*a.reference, sc.run.n, sc.path);
    }
    const app::AccuracyReport report = app::run_accuracy(sc, a);
    if (!o->out.empty())
      app::write_atomically(o->out,
                            [&](std::ostream& os) { os << to_json(report).dump(2) << '\n'; });
    print_machine(report.machine, report.warnings);
    fmt::print("{}", app::format_accuracy(report));
  });
}

} // namespace sortlast::cli
