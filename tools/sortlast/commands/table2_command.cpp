// `sortlast table2`: run the Table 2 scenario and print its breakdown beside the paper's.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"
#include "tools/sortlast/python_plot.hpp"

#include "tools/calibrate/table_comparison.hpp"
#include "tools/store/atomic_file.hpp"

#include <filesystem>
#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct Table2Options {
  std::string reference = "scenarios/reference/table2.toml";
  std::string scenario; // default: the reference's
  std::string out;
  std::string png; // a folder for the figures (empty: none)
  app::RunOptions run;
  app::SceneOverrides scene;
};
} // namespace

namespace {
// table2.png and fig9-table2.png in `dir`, from the results file (a temporary one beside the
// figures when the run writes none, removed after).
void draw_figures(const nlohmann::json& results, const std::string& out, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string source =
      !out.empty() ? out : (std::filesystem::path(dir) / ".table2-results.tmp.json").string();
  if (out.empty())
    app::write_atomically(source, [&](std::ostream& os) { os << results.dump() << '\n'; });
  const app::RemovedAtExit temporary(out.empty() ? source : std::string());
  for (const auto& [kind, name] : {std::pair{"table2", "table2.png"}, {"fig9", "fig9-table2.png"}})
    run_plot({kind, source, "--png", (std::filesystem::path(dir) / name).string()});
}
} // namespace

void register_table2(CLI::App& app) {
  auto o = std::make_shared<Table2Options>();
  CLI::App* cmd =
      app.add_subcommand("table2", "Reproduce the study's Table 2 and print it beside the paper's");
  CLI::Option* reference = cmd->add_option("--reference", o->reference,
                                           "reference table (default: the study's, from "
                                           "this directory or the source tree)")
                               ->capture_default_str();
  cmd->add_option("--scenario", o->scenario, "scenario (default: the one the reference names)");
  cmd->add_option("--out", o->out, "results file (default: the scenario's [output] json)");
  cmd->add_option("--png", o->png,
                  "also draw the figures into this folder: table2.png (our breakdown beside the "
                  "paper's) and fig9-table2.png (bytes per stage), by tools/plot.py");
  add_scene_options(cmd, o->scene);
  add_run_options(cmd, o->run);
  cmd->callback([o, reference] {
    // run from another directory: the study's table from the source tree the program came from
    if (reference->count() == 0 && !std::filesystem::exists(o->reference))
      o->reference = app::source_tree_path(o->reference);
    const app::ReferenceTable ref = app::load_reference(o->reference);
    app::Scenario sc = app::load_scenario(o->scenario.empty() ? ref.scenario : o->scenario);
    app::apply_scene_overrides(sc, o->scene);
    app::check_reference_scenario(ref, sc.run.n, sc.path);
    app::RunOptions run = o->run;
    run.methods = ref.order;
    const app::ScenarioResults results = app::run_scenario(sc, run);
    const app::TableComparison comparison = app::compare_with_reference(results, ref);
    nlohmann::json file = to_json(results);
    file["comparison"] = to_json(comparison);
    file["comparison"]["reference"] = ref.file;
    const std::string out = !o->out.empty() ? o->out : sc.run.output;
    if (!out.empty())
      app::write_atomically(out, [&](std::ostream& os) { os << file.dump(2) << '\n'; });
    print_machine(results.machine);
    fmt::print("{}", app::format_comparison(results, comparison, ref));
    fmt::print("wall {:.1f} s{}\n", results.wall_s, out.empty() ? "" : ", results in " + out);
    if (!o->png.empty()) draw_figures(file, out, o->png);
  });
}

} // namespace sortlast::cli
