// `sortlast case` (internal): simulate one (method, n, view) of a scenario in this process and
// write its per-processor results as JSON. `sortlast run` starts one such process per case.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"

#include "tools/store/atomic_file.hpp"

namespace sortlast::cli {

namespace {
struct CaseOptions {
  std::string scenario, out;
  app::CaseSpec spec;
  app::RunOverrides overrides;
  app::CacheOptions cache;
};
} // namespace

void register_case(CLI::App& app) {
  auto o = std::make_shared<CaseOptions>();
  CLI::App* cmd = app.add_subcommand("case", "simulate one case (used by run)");
  cmd->group(""); // internal: not listed in --help
  cmd->add_option("scenario", o->scenario)->required();
  cmd->add_option("--method", o->spec.method)->required();
  cmd->add_option("--n", o->spec.n)->required()->check(CLI::Range(1, 4096));
  cmd->add_option("--view", o->spec.view)->required()->check(view_index());
  cmd->add_option("--out", o->out)->required();
  cmd->add_option("--cache-dir", o->cache.directory);
  add_machine_options(cmd, o->overrides);
  cmd->callback([o] {
    const app::Scenario sc = app::load_scenario(o->scenario);
    const nlohmann::json j = app::to_json(app::run_case(sc, o->spec, o->overrides, o->cache));
    app::write_atomically(o->out, [&](std::ostream& os) { os << j.dump() << '\n'; });
  });
}

} // namespace sortlast::cli
