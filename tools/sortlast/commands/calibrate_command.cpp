// `sortlast calibrate REFERENCE.toml --rows BS,BSLMBRC`: fit the cost constants to the named
// reference rows only and write the calibration file.
#include "tools/sortlast/commands.hpp"

#include "sim/model/platform.hpp"
#include "tools/calibrate/calibration_fit.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct CalibrateOptions {
  std::string reference, from, out;
  app::FitOptions fit;
};

// The fitted parameters, one line each (the bandwidth as a rate).
void print_parameters(const app::FitResult& r) {
  for (const auto& p : r.parameters) {
    const bool time = p.name.find("inv_bandwidth") == std::string::npos;
    const bool latency = p.name == "latency_s";
    const double scale = latency ? 1e6 : 1e9;
    if (!time)
      fmt::print("  {:<22} {:>9.1f} MB/s  {}\n", "bandwidth", 1e-6 / p.value,
                 p.fitted
                     ? fmt::format("fitted (+- {:.0f} %, prior {:.1f} MB/s, bounds {:.0f}-{:.0f})",
                                   100 * p.spread / p.value, 1e-6 / p.prior, 1e-6 / p.high,
                                   1e-6 / p.low)
                     : "fixed at the prior");
    else
      fmt::print("  {:<22} {:>9.2f} {}    {}\n", p.name, scale * p.value, latency ? "us" : "ns",
                 p.fitted
                     ? fmt::format("fitted (+- {:.2f}, prior {:.2f}, bounds {:.2f}-{:.2f})",
                                   scale * p.spread, scale * p.prior, scale * p.low, scale * p.high)
                     : fmt::format("fixed at the prior"));
  }
}

// The fit's cells through the engine, the held-out and left-out rows, and their errors.
void print_cells(const app::FitResult& r, const char* target) {
  const std::vector<std::string> on_bound = app::at_bound_lines(r);
  if (on_bound.empty()) fmt::print("bounds: no fitted parameter ended on a bound\n");
  for (const std::string& line : on_bound) // the scene or the model is wrong, not the bound
    fmt::print("ON A BOUND: {}\n", line);
  fmt::print(
      "through the engine: {} iterations, surrogate = engine to {:.2f} % on the fitted cells\n",
      r.iterations, 100 * r.engine_discrepancy);
  for (const auto& c : r.cells)
    fmt::print("  {:<8} T_{}: {} {:6.2f} ms, engine {:6.2f} ms ({:+.1f} %)\n", c.row, c.part,
               target, c.target_ms, c.fitted_ms, 100.0 * (c.fitted_ms / c.target_ms - 1.0));
  double held = 0, loo = 0;
  for (const auto& h : r.held_out) {
    held += std::fabs(h.predicted_ms / h.paper_ms - 1) / double(r.held_out.size());
    fmt::print("  held out {:<8} T_all: {} {:6.2f} ms, predicted {:6.2f} ms ({:+.0f} %), "
               "bootstrap 5-95 %: {:.2f} - {:.2f} ms\n",
               h.row, target, h.paper_ms, h.predicted_ms, 100 * (h.predicted_ms / h.paper_ms - 1),
               h.low_ms, h.high_ms);
  }
  for (const auto& h : r.leave_one_out) {
    loo += std::fabs(h.predicted_ms / h.paper_ms - 1) / double(r.leave_one_out.size());
    fmt::print("  left out {:<8} T_all: {} {:6.2f} ms, predicted from the other rows {:6.2f} ms "
               "({:+.0f} %)\n",
               h.row, target, h.paper_ms, h.predicted_ms, 100 * (h.predicted_ms / h.paper_ms - 1));
  }
  if (!r.held_out.empty()) fmt::print("held-out mean |T_all error| {:.0f} %\n", 100 * held);
  if (!r.leave_one_out.empty())
    fmt::print("leave-one-row-out mean |T_all error| {:.0f} %\n", 100 * loo);
}

void run_calibrate(const CalibrateOptions& o, const std::string& command) {
  const app::ReferenceTable ref =
      o.from.empty() ? app::load_reference(o.reference) : app::reference_from_results(o.from);
  const app::Scenario sc = app::load_scenario(ref.scenario);
  app::check_reference_scenario(ref, sc.run.n, sc.path);
  if (ref.views != 0 && ref.views != sc.scene.sweep.views)
    throw std::runtime_error(fmt::format(
        "{}: cases: measured over {} views, the scenario {} has {} (calibrate needs all of them)",
        ref.file, ref.views, ref.scenario, sc.scene.sweep.views));
  for (const std::string& row : o.fit.rows)
    if (std::find(ref.skipped.begin(), ref.skipped.end(), row) != ref.skipped.end())
      throw std::invalid_argument(fmt::format(
          "calibrate --rows {}: a byte-codec method, left out of the fit (its costs are not "
          "calibrated)",
          row));
  const sim::PlatformSpec platform = sim::load_platform(sc.run.platform, sc.run.platform_dir);
  app::FitOptions fit = o.fit;
  fit.target_description =
      o.from.empty()
          ? fmt::format("the rows of {} (one Pentium III 1 GHz CPU, the study's)", o.reference)
          : fmt::format("the measured breakdowns of {} (the machine it was run on)", o.from);
  fit.compute_host = o.from.empty() ? "Pentium III 1 GHz, the study's CPU"
                                    : fmt::format("the machine {} was measured on", o.from);
  fit.platform = platform.name;
  if (fit.priors.empty()) {
    if (platform.calibration.empty())
      throw std::runtime_error(
          fmt::format("{}: no calibration file to derive the priors from", platform.file));
    fit.priors = platform.calibration.substr(0, platform.calibration.size() - 5) + "-priors.toml";
  }
  const std::string out = o.out.empty() ? platform.calibration : o.out;
  const app::FitResult r = app::fit_calibration(ref, sc, platform, fit);
  const char* target = o.from.empty() ? "paper" : "measured";
  if (!ref.skipped.empty())
    fmt::print("not fitted to: {} (byte codecs: their costs are not calibrated)\n",
               fmt::join(ref.skipped, ", "));
  app::write_calibration(out, r, fit, command);
  fmt::print("fitted to {} rows of {}: {} ({} cells)\n", fit.rows.size(), ref.file,
             fmt::join(fit.rows, ", "), r.cells.size());
  fmt::print(
      "identifiability: all {} parameters at the priors: Jacobian rank {}, condition {:.3g}; "
      "fitted {}: condition {:.3g} there (at most {:g}), {:.3g} at the solution\n",
      r.parameters.size(), r.at_prior.rank, r.at_prior.condition,
      r.fitted_set.singular_values.size(), r.fitted_at_prior.condition, fit.max_condition,
      r.fitted_set.condition);
  print_parameters(r);
  print_cells(r, target);
  fmt::print("wrote {}\n", out);
}
} // namespace

void register_calibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Fit per-operation costs to named rows of a reference table");
  CLI::Option* reference = cmd->add_option(
      "reference", o->reference, "reference table (TOML), e.g. scenarios/reference/table2.toml");
  CLI::Option* from =
      cmd->add_option("--from", o->from,
                      "fit to measured results instead: a results file of build/sortlast-mpi "
                      "(or of sortlast run), one row per method");
  reference->excludes(from);
  from->excludes(reference);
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
  cmd->add_option("--fit", o->fit.fit,
                  "parameters to fit (default: those the rows determine, by the Jacobian's "
                  "pivoted QR); the others keep their priors")
      ->delimiter(',');
  cmd->add_option("--max-condition", o->fit.max_condition,
                  "largest condition number of the fitted parameters' Jacobian")
      ->check(CLI::Range(1.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--bootstrap", o->fit.bootstrap, "resamples of the views for the spread")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  cmd->add_flag("!--no-cross-validation", o->fit.cross_validation,
                "skip the leave-one-row-out fits");
  cmd->add_option("--jobs", o->fit.jobs, "cases recorded in parallel when traces are missing")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->callback([o, cmd] {
    if (o->reference.empty() && o->from.empty())
      throw CLI::RequiredError("calibrate: a reference table or --from RESULTS");
    std::string command = "sortlast calibrate " +
                          (o->from.empty() ? o->reference : "--from " + o->from) + " --rows " +
                          fmt::format("{}", fmt::join(o->fit.rows, ","));
    if (o->fit.network) command += " --network";
    if (!o->fit.fit.empty()) command += fmt::format(" --fit {}", fmt::join(o->fit.fit, ","));
    (void)cmd;
    run_calibrate(*o, command);
  });
}

} // namespace sortlast::cli
