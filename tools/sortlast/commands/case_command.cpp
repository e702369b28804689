// `sortlast case` (internal): simulate views of one (method, n) of a scenario in this process,
// on one engine in view order (case_runner.hpp, simulate_group), and write each view's
// per-processor results as JSON to its --out. `sortlast run --per-process` starts one such
// process per (method, n).
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"

#include "tools/store/atomic_file.hpp"

namespace sortlast::cli {

namespace {
struct CaseOptions {
  std::string scenario, method;
  int n = 1;
  std::vector<int> views;
  std::vector<std::string> outs;
  app::RunOverrides overrides;
  app::CacheOptions cache;
};
} // namespace

void register_case(CLI::App& app) {
  auto o = std::make_shared<CaseOptions>();
  CLI::App* cmd = app.add_subcommand("case", "simulate one case (used by run)");
  cmd->group(""); // internal: not listed in --help
  cmd->add_option("scenario", o->scenario)->required();
  cmd->add_option("--method", o->method)->required();
  cmd->add_option("--n", o->n)->required()->check(CLI::Range(1, 4096));
  cmd->add_option("--view", o->views, "a view (repeated: one --out each)")
      ->required()
      ->check(view_index());
  cmd->add_option("--out", o->outs, "the view's results (one per --view)")->required();
  cmd->add_option("--cache-dir", o->cache.directory);
  add_machine_options(cmd, o->overrides);
  cmd->callback([o] {
    if (o->views.size() != o->outs.size())
      throw std::invalid_argument(fmt::format("case: {} --view for {} --out: one --out a view",
                                              o->views.size(), o->outs.size()));
    const app::Scenario sc = app::load_scenario(o->scenario);
    std::vector<app::CaseSpec> specs;
    for (int v : o->views)
      specs.push_back({o->method, o->n, v});
    const std::vector<app::CaseDocument> docs =
        app::run_case_group(sc, specs, o->overrides, o->cache);
    for (std::size_t k = 0; k < docs.size(); ++k) {
      const nlohmann::json j = app::to_json(docs[k]);
      app::write_atomically(o->outs[k], [&](std::ostream& os) { os << j.dump() << '\n'; });
    }
  });
}

} // namespace sortlast::cli
