// `sortlast run SCENARIO.toml`: every case of a scenario, simulated, written as one JSON file.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"

#include "tools/store/atomic_file.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct RunCommandOptions {
  std::string scenario, out;
  app::RunOptions run;
  app::SceneOverrides scene;
};

void print_summary(const app::ScenarioResults& results) {
  std::size_t w = 8; // the longest method name (bswap-interleaved-MBR-zlib)
  for (const app::CaseResult& c : results.cases)
    w = std::max(w, c.method.size());
  fmt::print("{:<{}} {:>5} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}   {}\n", "method", w, "n", "T_cpy",
             "T_syn", "T_com", "T_cal", "T_fin", "T_all", "(ms, mean over processors and views)");
  for (const app::CaseResult& c : results.cases) {
    const app::BreakdownMs& b = c.breakdown_ms;
    fmt::print("{:<{}} {:>5} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f}\n", c.method, w,
               c.n, b[0], b[1], b[2], b[3], b[4], b[5]);
  }
}
} // namespace

void register_run(CLI::App& app) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd =
      app.add_subcommand("run", "Simulate every case of a scenario and write the results as JSON");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML)")->required();
  cmd->add_option("--out", o->out,
                  "results file (default: the scenario's [output] json, else none)");
  add_scene_options(cmd, o->scene);
  add_run_options(cmd, o->run);
  cmd->callback([o] {
    app::Scenario sc = app::load_scenario(o->scenario);
    app::apply_scene_overrides(sc, o->scene);
    const app::ScenarioResults results = app::run_scenario(sc, o->run);
    const std::string out = !o->out.empty() ? o->out : sc.run.output;
    if (!out.empty())
      app::write_atomically(out, [&](std::ostream& os) { os << to_json(results).dump(2) << '\n'; });
    print_machine(results.machine);
    print_summary(results);
    fmt::print("wall {:.1f} s, {}\n", results.wall_s,
               out.empty() ? "no results file written (--out FILE, or [output] json in the "
                             "scenario)"
                           : "results in " + out);
  });
}

} // namespace sortlast::cli
