// `sortlast platform-xml PLATFORM --nodes N`, or `--scenario SCENARIO.toml`: the platform as
// SimGrid XML (a <cluster>), for tools that read platforms only from XML: smpirun
// (tools/smpi-crosscheck.sh) and ns-3. With a scenario it is the machine that scenario's cases
// run on: its platform with the calibration's fitted network, as many nodes as its largest n.
#include "tools/sortlast/commands.hpp"

#include "sim/model/platform.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/study/case_setup.hpp"
#include "tools/study/scenario.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <iostream>

namespace sortlast::cli {

void register_platform_xml(CLI::App& app) {
  struct Options {
    std::string platform, scenario, out;
    int nodes = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "platform-xml", "Write a platform as SimGrid XML (a <cluster>: smpirun, ns-3)");
  cmd->add_option("platform", o->platform,
                  "platform name under platforms/ or a .toml path (default: the scenario's)");
  cmd->add_option("--scenario", o->scenario,
                  "the machine of this scenario: its platform, the calibration's network");
  cmd->add_option("--nodes", o->nodes, "hosts to declare, node-0 ... (default: the scenario's)")
      ->check(CLI::Range(1, 1 << 20));
  cmd->add_option("--out", o->out, "XML file (default: standard output)");
  cmd->callback([o] {
    sim::PlatformSpec spec;
    int nodes = o->nodes;
    if (!o->scenario.empty()) {
      const app::Scenario sc = app::load_scenario(o->scenario);
      app::RunOverrides ov;
      ov.platform = o->platform;
      spec = app::resolve_machine(sc, ov).platform;
      if (nodes == 0)
        nodes =
            (*std::max_element(sc.run.n.begin(), sc.run.n.end()) + sc.run.processors_per_node - 1) /
            sc.run.processors_per_node;
    } else if (!o->platform.empty()) {
      spec = sim::load_platform(o->platform, app::source_tree_path("platforms"));
    } else {
      throw CLI::RequiredError("platform-xml: a platform or --scenario");
    }
    if (nodes == 0) throw CLI::RequiredError("platform-xml: --nodes (no scenario to take it from)");
    if (nodes > spec.max_nodes)
      throw std::runtime_error(
          fmt::format("platform {}: {} nodes asked, it has {}", spec.name, nodes, spec.max_nodes));
    const std::string xml = sim::cluster_xml(spec, nodes);
    if (o->out.empty())
      std::cout << xml;
    else
      app::write_atomically(o->out, [&](std::ostream& os) { os << xml; });
  });
}

} // namespace sortlast::cli
