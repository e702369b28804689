// `sortlast check SCENARIO.toml [--junit FILE] [--json FILE] [--update-baseline]`: runs the
// scenario (warm caches replay its traces) and evaluates every `[[expect]]` entry
// (tools/study/expectations.hpp). One line per expectation; exit 0 when all hold, 1 when one
// fails. Runs are deterministic (noise draws are seeded), so a pipeline's verdict is the same
// on every run of the same code and data.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"

#include "tools/store/atomic_file.hpp"
#include "tools/study/expectations.hpp"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <set>

namespace sortlast::cli {

namespace {
struct CheckOptions {
  std::string scenario, junit, json;
  bool update_baseline = false;
  app::RunOptions run;
};

// JUnit XML (the Ant schema most CI systems read): one testsuite, one testcase per expectation,
// a <failure> for each that failed. Written with Boost.PropertyTree, which escapes the text.
void write_junit(const std::string& path, const std::string& scenario,
                 const std::vector<app::ExpectationOutcome>& outcomes, double wall_s) {
  namespace pt = boost::property_tree;
  pt::ptree suite;
  int failures = 0;
  for (const auto& o : outcomes)
    failures += o.passed ? 0 : 1;
  const std::string suite_name = std::filesystem::path(scenario).stem().string();
  suite.put("<xmlattr>.name", "sortlast check " + suite_name);
  suite.put("<xmlattr>.tests", outcomes.size());
  suite.put("<xmlattr>.failures", failures);
  suite.put("<xmlattr>.errors", 0);
  suite.put("<xmlattr>.time", fmt::format("{:.3f}", wall_s));
  for (const auto& o : outcomes) {
    pt::ptree tc;
    tc.put("<xmlattr>.classname", suite_name);
    tc.put("<xmlattr>.name", o.name);
    tc.put("<xmlattr>.time", "0");
    const std::string text = fmt::format("measured {}; expected {}{}", o.measured, o.bound,
                                         o.detail.empty() ? "" : "; " + o.detail);
    if (!o.passed) {
      pt::ptree failure;
      failure.put("<xmlattr>.message", text);
      failure.put("<xmlattr>.type", "expectation");
      failure.put_value(text);
      tc.add_child("failure", failure);
    } else {
      tc.put("system-out", text);
    }
    suite.add_child("testcase", tc);
  }
  pt::ptree root;
  root.add_child("testsuites.testsuite", suite);
  app::write_atomically(path, [&](std::ostream& os) {
    pt::write_xml(os, root, pt::xml_writer_make_settings<std::string>(' ', 2));
  });
}

nlohmann::json report(const std::string& scenario,
                      const std::vector<app::ExpectationOutcome>& outcomes) {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["passed"] =
      std::all_of(outcomes.begin(), outcomes.end(), [](const auto& o) { return o.passed; });
  j["expectations"] = nlohmann::json::array();
  for (const auto& o : outcomes)
    j["expectations"].push_back({{"name", o.name},
                                 {"passed", o.passed},
                                 {"measured", o.measured},
                                 {"bound", o.bound},
                                 {"detail", o.detail}});
  return j;
}
} // namespace

void register_check(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Run a scenario and check its [[expect]] entries (exit 1 if one fails)");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML) with [[expect]] entries")
      ->required();
  cmd->add_option("--junit", o->junit, "write a JUnit XML report, one testcase per expectation");
  cmd->add_option("--json", o->json, "write a JSON report");
  cmd->add_flag("--update-baseline", o->update_baseline,
                "rewrite the results files that baseline expectations name with this run's");
  add_run_options(cmd, o->run);
  cmd->callback([o] {
    const app::Scenario sc = app::load_scenario(o->scenario);
    if (sc.expectations.empty())
      throw std::runtime_error(fmt::format("{}: no [[expect]] entries to check", o->scenario));
    o->run.quiet = true;
    const app::ScenarioResults results = app::run_scenario(sc, o->run);
    std::set<std::string> rewritten; // two entries may name one file
    if (o->update_baseline)
      for (const app::Expectation& e : sc.expectations)
        if (e.kind == app::Expectation::Kind::Baseline && rewritten.insert(e.baseline).second) {
          app::write_atomically(e.baseline,
                                [&](std::ostream& os) { os << to_json(results).dump(2) << '\n'; });
          fmt::print("baseline {} rewritten from this run\n", e.baseline);
        }
    const auto outcomes = app::evaluate_expectations(sc.expectations, results.cases);
    print_machine(results.machine);
    int failed = 0;
    for (const auto& r : outcomes) {
      failed += r.passed ? 0 : 1;
      fmt::print("{} {}: {}{}{}\n", r.passed ? "passed" : "FAILED", r.name, r.measured,
                 r.bound.empty() ? "" : ", expected " + r.bound,
                 r.detail.empty() ? "" : " (" + r.detail + ")");
    }
    fmt::print("{} of {} expectations hold ({}), wall {:.1f} s\n", outcomes.size() - failed,
               outcomes.size(), o->scenario, results.wall_s);
    if (!o->junit.empty()) write_junit(o->junit, o->scenario, outcomes, results.wall_s);
    if (!o->json.empty())
      app::write_atomically(
          o->json, [&](std::ostream& os) { os << report(o->scenario, outcomes).dump(2) << '\n'; });
    if (failed > 0) throw CheckFailed{};
  });
}

} // namespace sortlast::cli
