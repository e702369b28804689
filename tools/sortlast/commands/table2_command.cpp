// `sortlast table2`: run the Table 2 scenario and print its breakdown beside the paper's.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"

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
  app::RunOptions run;
};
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
  add_run_options(cmd, o->run);
  cmd->callback([o, reference] {
    // run from another directory: the study's table from the source tree the program came from
    if (reference->count() == 0 && !std::filesystem::exists(o->reference))
      o->reference = app::source_tree_path(o->reference);
    const app::ReferenceTable ref = app::load_reference(o->reference);
    const app::Scenario sc = app::load_scenario(o->scenario.empty() ? ref.scenario : o->scenario);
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
  });
}

} // namespace sortlast::cli
