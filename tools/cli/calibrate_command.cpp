// `sortlast calibrate REFERENCE.toml --rows BS,BSLMBRC`: fit the cost constants to the named
// reference rows only and write the calibration file.
#include "commands.hpp"

#include "app/calibration_fit.hpp"
#include "platform.hpp"

#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct CalibrateOptions {
  std::string reference, out;
  app::FitOptions fit;
};

void run_calibrate(const CalibrateOptions& o, const std::string& command) {
  const app::ReferenceTable ref = app::load_reference(o.reference);
  const app::Scenario sc = app::load_scenario(ref.scenario);
  const sim::PlatformSpec platform = sim::load_platform(sc.run.platform, sc.run.platform_dir);
  app::FitOptions fit = o.fit;
  if (fit.priors.empty()) {
    if (platform.calibration.empty())
      throw std::runtime_error(
          fmt::format("{}: no calibration file to derive the priors from", platform.file));
    fit.priors = platform.calibration.substr(0, platform.calibration.size() - 5) + "-priors.toml";
  }
  const std::string out = o.out.empty() ? platform.calibration : o.out;
  const app::FitResult r = app::fit_calibration(ref, sc, platform, fit);
  app::write_calibration(out, r, fit, command);
  fmt::print("fitted to {} rows of {}: {}\n", fit.rows.size(), ref.file, fmt::join(fit.rows, ", "));
  for (const std::string& name : sim::cost_parameter_names()) {
    sim::CostModel c = r.costs;
    fmt::print("  {:<16} {:>9.2f} ns\n", name, 1e9 * sim::cost_parameter(c, name));
  }
  if (r.network)
    fmt::print("  latency {:.2f} us, bandwidth {:.1f} MB/s\n", 1e6 * r.network->latency_s,
               r.network->bandwidth_Bps / 1e6);
  for (const auto& c : r.cells)
    fmt::print("  {:<8} T_{}: paper {:6.2f} ms, fitted {:6.2f} ms ({:+.1f} %)\n", c.row, c.part,
               c.target_ms, c.fitted_ms, 100.0 * (c.fitted_ms / c.target_ms - 1.0));
  fmt::print("wrote {}\n", out);
}
} // namespace

void register_calibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Fit per-operation costs to named rows of a reference table");
  cmd->add_option("reference", o->reference,
                  "reference table (TOML), e.g. scenarios/reference/table2.toml")
      ->required();
  cmd->add_option("--rows", o->fit.rows, "reference rows to fit (the others stay held out)")
      ->required()
      ->delimiter(',');
  cmd->add_flag("--network", o->fit.network,
                "also fit network latency and bandwidth to the rows' T_com");
  cmd->add_option("--priors", o->fit.priors,
                  "prior costs (default: the platform's <calibration>-priors.toml)");
  cmd->add_option("--out", o->out,
                  "calibration file to write (default: the platform's calibration file)");
  cmd->add_option("--cache-dir", o->fit.cache.directory, "subimage cache")->capture_default_str();
  cmd->callback([o, cmd] {
    std::string command = "sortlast calibrate " + o->reference + " --rows " +
                          fmt::format("{}", fmt::join(o->fit.rows, ","));
    if (o->fit.network) command += " --network";
    (void)cmd;
    run_calibrate(*o, command);
  });
}

} // namespace sortlast::cli
