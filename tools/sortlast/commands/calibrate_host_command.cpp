// `sortlast calibrate-host [--scenario S] [--reps R] --out FILE`: this machine's per-operation
// compute costs, measured with the real kernels (tools/calibrate/host_calibration.hpp), as a
// calibration file that `run --costs FILE` charges.
#include "tools/sortlast/commands.hpp"

#include "tools/calibrate/host_calibration.hpp"
#include "tools/study/scenario.hpp"

#include <fmt/format.h>

namespace sortlast::cli {

void register_calibrate_host(CLI::App& app) {
  struct Options {
    app::HostCalibrationOptions host;
    std::string out, cache_dir;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate-host", "Measure this machine's per-operation compute costs with the real kernels");
  cmd->add_option("--scenario", o->host.scenario,
                  "the scene whose subimages are composited (default: scenarios/ci-mpi.toml)");
  cmd->add_option("--n", o->host.n, "processor counts (powers of two; default: the scenario's)")
      ->check(CLI::Range(2, 4096));
  cmd->add_option("--reps", o->host.repetitions, "repetitions, one fit each (default 5)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--out", o->out, "calibration file to write (default: print only)");
  cmd->add_option("--cache-dir", o->host.cache_dir, "subimage cache directory");
  cmd->callback([o] {
    if (o->host.scenario.empty()) o->host.scenario = app::source_tree_path("scenarios/ci-mpi.toml");
    const app::HostCalibration c = app::calibrate_host(o->host);
    fmt::print("calibrate-host: {} ({} logical CPUs, {}), {}\n", c.host.at("cpu"),
               c.host.at("logical_cpus"), c.host.at("memory"), c.host.at("date"));
    fmt::print("  {} cases a repetition ({} methods x {} views x n = {}), {} repetitions; RMS "
               "relative residual {:.1f} %\n",
               c.cases, c.methods.size(), c.views, fmt::join(c.n, ", "), c.repetitions,
               100 * c.rms_relative_residual);
    for (const app::HostCostEstimate& e : c.costs)
      fmt::print("  {:<26} {:>9.3f} ns   [{:.3f} - {:.3f}] over repetitions\n", e.name,
                 1e9 * e.median, 1e9 * e.low, 1e9 * e.high);
    if (!o->out.empty()) {
      std::string command = "sortlast calibrate-host --scenario " + o->host.scenario;
      if (!o->host.n.empty()) command += fmt::format(" --n {}", fmt::join(o->host.n, " --n "));
      command += fmt::format(" --reps {} --out {}", o->host.repetitions, o->out);
      app::write_host_calibration(o->out, c, command);
      fmt::print("wrote {}\n", o->out);
    }
  });
}

} // namespace sortlast::cli
