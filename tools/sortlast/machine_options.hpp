#pragma once
// Options every simulating command shares: overrides of the scenario's machine, cache, jobs.
#include "sim/model/platform.hpp"
#include "tools/run/scenario_run.hpp"
#include "tools/study/scenario.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <memory>
#include <string>
#include <vector>

namespace sortlast::cli {

// --volume and --transfer-function: the scenario's scene on your own data or another preset.
inline void add_scene_options(CLI::App* cmd, app::SceneOverrides& o) {
  cmd->add_option("--volume", o.volume,
                  "the volume instead of the scenario's: a phantom name, a .nrrd/.nhdr, .mha/.mhd "
                  "or .nii/.nii.gz file, or a DICOM series' directory");
  cmd->add_option(
      "--transfer-function", o.transfer_function,
      "a transfer-function preset instead of the scenario's (sortlast list names them)");
}

inline void add_machine_options(CLI::App* cmd, app::RunOverrides& o) {
  const std::vector<std::string> models = sim::network_model_names();
  std::string listed; // "CM02, LV08, SMPI or ns-3"
  for (std::size_t i = 0; i < models.size(); ++i)
    listed += (i == 0 ? "" : i + 1 == models.size() ? " or " : ", ") + models[i];
  cmd->add_option("--model", o.model, "network model: " + listed + " (overrides the scenario)")
      ->check(CLI::IsMember(models));
  cmd->add_option("--platform", o.platform,
                  "platform name under platforms/ or a .toml path: a what-if, at the platform's "
                  "datasheet network unless --network-values fitted");
  cmd->add_option("--network-values", o.network_values,
                  "the network's latency and bandwidth: fitted (the calibration's, on the "
                  "platform it was fitted on) or datasheet (the platform file's); default: the "
                  "scenario's run.network_values, \"auto\": fitted on the scenario's own "
                  "platform, datasheet under --platform")
      ->check(CLI::IsMember({"fitted", "datasheet"}));
  // no CLI::ExistingFile: a missing file is a bad file (exit 1, named by the reader), not misuse
  cmd->add_option("--costs", o.costs, "calibration file (per-operation costs)");
  cmd->add_option("--noise", o.noise,
                  "the platform's system noise: on or off (overrides the scenario's run.noise)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--seeds", o.seeds,
                  "noise draws per case (overrides run.seeds; results give mean and spread)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--replay", o.replay,
                  "the engine, live and replayed: activities (SimGrid activities, no actor; the "
                  "default) or actors (one SimGrid actor per processor, the reference)")
      ->check(CLI::IsMember({"actors", "activities"}));
}

// What was simulated, before the results: the machine line on stdout, its warnings on stderr.
inline void print_machine(const std::string& line, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    fmt::print(stderr, "{}\n", w);
  fmt::print("{}\n", line);
}
inline void print_machine(const app::MachineSpec& machine) {
  print_machine(app::machine_line(machine), machine.warnings);
}

inline void add_run_options(CLI::App* cmd, app::RunOptions& o) {
  add_machine_options(cmd, o.overrides);
  cmd->add_option("--jobs", o.jobs, "cases simulated in parallel (one process each)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--cache-dir", o.cache.directory,
                  "subimage and work-trace cache (default: $SORTLAST_CACHE_DIR, else "
                  "$XDG_CACHE_HOME/sortlast, else ~/.cache/sortlast)")
      ->capture_default_str();
  cmd->add_option("--case-timeout", o.case_timeout_s,
                  "wall seconds a case may run before it is killed and the run fails (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  // the path before fork_pool: `sortlast case` per case (benchmarks and equivalence tests)
  cmd->add_flag("--per-process", o.per_process, "")->group("");
}

} // namespace sortlast::cli
