#include "tools/run/scenario_run.hpp"
#include "tools/store/code_version.hpp"

#include "compositing/method.hpp"
#include "compositing/schedules/registry.hpp"
#include "tools/run/process_pool.hpp"
#include "tools/store/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <unistd.h>

namespace sortlast::app {

namespace {
// --case-timeout is per case: a group's child has as many times as the largest group has cases.
double group_timeout_s(const RunOptions& o, const std::vector<std::vector<std::size_t>>& groups) {
  std::size_t largest = 1;
  for (const auto& g : groups)
    largest = std::max(largest, g.size());
  return o.case_timeout_s * double(largest);
}

// The path every case took before fork_pool: this program run again per group of cases
// (`sortlast case`, case_groups, as the forked path groups them), kept to measure the forked path
// against and to check that both give the same results.
std::map<std::pair<int, std::string>, std::vector<CaseDocument>>
run_cases_per_process(const Scenario& sc, const RunOptions& o, const MachineSpec& machine,
                      const std::vector<std::string>& methods,
                      const std::function<void()>& progress, std::size_t& total) {
  const int views = sc.scene.sweep.views;
  const std::string tmp_dir =
      (std::filesystem::path(o.cache.directory) / fmt::format("run-{}", ::getpid())).string();
  std::filesystem::create_directories(tmp_dir);
  std::vector<CaseSpec> specs;
  for (int n : sc.run.n)
    for (const std::string& m : methods)
      for (int v = 0; v < views; ++v)
        specs.push_back({m, n, v});
  const std::vector<std::vector<std::size_t>> groups = case_groups(specs, machine.model);
  std::vector<std::string> outs(specs.size());
  std::vector<ChildJob> children;
  for (const std::vector<std::size_t>& g : groups) {
    const CaseSpec& first = specs[g.front()];
    ChildJob c;
    c.label =
        fmt::format("{} n={} views {}-{}", first.method, first.n, first.view, specs[g.back()].view);
    c.args = {"case", sc.path, "--method", first.method, "--n", std::to_string(first.n)};
    for (std::size_t i : g) {
      outs[i] =
          fmt::format("{}/{}-{}-{}.json", tmp_dir, specs[i].method, specs[i].n, specs[i].view);
      c.args.insert(c.args.end(), {"--view", std::to_string(specs[i].view), "--out", outs[i]});
    }
    c.args.insert(c.args.end(), {"--cache-dir", o.cache.directory});
    if (!o.overrides.model.empty()) c.args.insert(c.args.end(), {"--model", o.overrides.model});
    if (!o.overrides.platform.empty())
      c.args.insert(c.args.end(), {"--platform", o.overrides.platform});
    if (!o.overrides.costs.empty()) c.args.insert(c.args.end(), {"--costs", o.overrides.costs});
    if (!o.overrides.network_values.empty())
      c.args.insert(c.args.end(), {"--network-values", o.overrides.network_values});
    if (!o.overrides.noise.empty()) c.args.insert(c.args.end(), {"--noise", o.overrides.noise});
    if (o.overrides.seeds > 0)
      c.args.insert(c.args.end(), {"--seeds", std::to_string(o.overrides.seeds)});
    if (!o.overrides.replay.empty()) c.args.insert(c.args.end(), {"--replay", o.overrides.replay});
    children.push_back(c);
  }
  total = specs.size();
  try {
    run_children(
        children, o.jobs,
        [&](std::size_t g) {
          for (std::size_t k = 0; k < groups[g].size(); ++k)
            progress();
        },
        group_timeout_s(o, groups));
  } catch (...) {
    std::filesystem::remove_all(tmp_dir);
    throw;
  }
  std::map<std::pair<int, std::string>, std::vector<CaseDocument>> grouped;
  try {
    for (std::size_t i = 0; i < specs.size(); ++i)
      grouped[{specs[i].n, specs[i].method}].push_back(read_case_document(outs[i]));
  } catch (...) {
    std::filesystem::remove_all(tmp_dir);
    throw;
  }
  std::filesystem::remove_all(tmp_dir);

  return grouped;
}
// Renders one view on a tree into the cache (a hit only reads it), saying so when it rendered.
void render_view(SceneRenderer& renderer, const CompositingTree& tree, int view, int n, int views,
                 bool quiet) {
  const RenderedView rv = renderer.render(tree, view);
  StopOnSignal::throw_if_received();
  if (!quiet && !rv.cache_hit)
    fmt::print(stderr, "rendered view {}/{} for n = {} in {:.1f} s\n", view + 1, views, n,
               rv.volume_wall_s + rv.render_wall_s);
}

// Renders once, here, what the per-process children will read from the cache: one rendering
// per decomposition the methods' schedules need (the binary tree for every power-of-two
// schedule of a power-of-two n). A view whose every case has an intact work trace in the cache
// is not even read: the cases replay their traces and never touch a pixel (a damaged trace is
// recorded again, live, so its view is rendered here first, once, not by each case's child).
void render_scenario(const Scenario& sc, const RunOptions& o,
                     const std::vector<std::string>& methods) {
  const int views = sc.scene.sweep.views;
  SceneRenderer renderer(sc.scene, o.cache);
  for (int n : sc.run.n) {
    std::set<std::string> shapes;
    for (const std::string& m : methods) {
      const CompositingTree tree = schedule_tree(method_by_name(m).schedule, n);
      if (!shapes.insert(tree.shape()).second) continue;
      for (int v = 0; v < views; ++v)
        if (!view_traced(renderer, o.cache, methods, n, v, tree.shape()))
          render_view(renderer, tree, v, n, views, o.quiet);
    }
  }
}

// The views the prepared cases still need pixels for (those without an intact work trace),
// rendered here once each, on a renderer of their own that is dropped before the children are
// forked: the volumes the renders built are not inherited.
void render_missing_views(const Scenario& sc, const RunOptions& o,
                          const std::vector<PreparedCase>& cases) {
  SceneRenderer renderer(sc.scene, o.cache);
  std::set<std::pair<std::string, int>> done;
  for (const PreparedCase& c : cases) {
    if (c.replays()) continue;
    const CompositingTree& tree = c.schedule->tree();
    if (done.insert({tree.shape(), c.spec.view}).second)
      render_view(renderer, tree, c.spec.view, c.spec.n, sc.scene.sweep.views, o.quiet);
  }
}

// One forked child per group of cases (process_pool.hpp, case_groups): the scenario, schedules
// and work traces are prepared here once and inherited; each child builds one engine and runs
// its group's views on it, one after another.
std::map<std::pair<int, std::string>, std::vector<CaseDocument>>
run_cases_forked(const Scenario& sc, const RunOptions& o, const MachineSpec& machine,
                 const std::vector<std::string>& methods, const std::function<void()>& progress,
                 std::size_t& total) {
  const int views = sc.scene.sweep.views;
  std::map<std::pair<int, std::string>, std::vector<CaseDocument>> grouped;
  SceneRenderer renderer(sc.scene, o.cache);
  std::vector<PreparedCase> cases;
  std::vector<CaseSpec> specs;
  for (int n : sc.run.n)
    for (const std::string& m : methods)
      for (int v = 0; v < views; ++v) {
        cases.push_back(prepare_case(sc, renderer, {m, n, v}, o.cache, TraceRead::InChild));
        specs.push_back(cases.back().spec);
        StopOnSignal::throw_if_received();
      }
  render_missing_views(sc, o, cases);
  total = cases.size();
  const std::vector<std::vector<std::size_t>> groups = case_groups(specs, machine.model);
  std::vector<CaseDocument> docs(cases.size());
  ForkJobs jobs;
  jobs.count = groups.size();
  jobs.work = [&](std::size_t g) {
    std::vector<const PreparedCase*> members;
    for (std::size_t i : groups[g])
      members.push_back(&cases[i]);
    return simulate_group_text(sc, machine, members, renderer, o.cache);
  };
  jobs.label = [&](std::size_t g) {
    const CaseSpec& s = specs[groups[g].front()];
    return fmt::format("{} n={} views {}-{}", s.method, s.n, s.view, specs[groups[g].back()].view);
  };
  jobs.on_done = [&](std::size_t g, std::string&& text) {
    std::vector<CaseDocument> in =
        group_documents(text, groups[g].size(), "cases " + jobs.label(g));
    for (std::size_t k = 0; k < in.size(); ++k) {
      docs[groups[g][k]] = std::move(in[k]);
      progress();
    }
  };
  jobs.timeout_s = group_timeout_s(o, groups);
  run_forked(jobs, o.jobs);
  for (std::size_t i = 0; i < cases.size(); ++i)
    grouped[{cases[i].spec.n, cases[i].spec.method}].push_back(std::move(docs[i]));
  return grouped;
}

// The results' "machine": everything that fixes the simulated machine.
nlohmann::json machine_document(const ScenarioResults& results) {
  const MachineSpec& machine = results.machine;
  nlohmann::json r;
  r["machine"] = {{"platform", machine.platform.name},
                  {"platform_file", machine.platform.file},
                  {"bandwidth_Bps", machine.platform.bandwidth_Bps},
                  {"latency_s", machine.platform.latency_s},
                  {"network_values", machine.network_values},
                  {"bandwidth_source", machine.bandwidth_source},
                  {"latency_source", machine.latency_source},
                  {"datasheet_bandwidth_Bps", machine.datasheet_bandwidth_Bps},
                  {"datasheet_latency_s", machine.datasheet_latency_s},
                  {"compute_host", machine.calibration.compute_host},
                  {"warnings", machine.warnings},
                  {"summary", machine_line(machine)},
                  {"backbone", machine.platform.backbone},
                  {"model", machine.model},
                  {"crosstraffic", results.crosstraffic},
                  {"surf_precision_s", results.precision.clock_s},
                  {"maxmin_precision", results.precision.sharing},
                  {"processors_per_node", results.processors_per_node},
                  {"calibration_file", machine.calibration.file},
                  {"calibration_rows", machine.calibration.rows},
                  {"calibration_command", machine.calibration.command},
                  {"noise", machine.noise ? "on" : "off"},
                  {"seeds", machine.seeds}};
  nlohmann::json loo = nlohmann::json::array();
  for (const auto& l : machine.calibration.leave_one_out)
    loo.push_back({{"row", l.row}, {"paper_ms", l.paper_ms}, {"predicted_ms", l.predicted_ms}});
  r["machine"]["calibration_leave_one_out"] = loo;
  r["machine"]["calibration_at_bound"] = machine.calibration.at_bound;
  // only beside a [topology] other than the star: star results stay as they were
  if (!machine.platform.topology.star())
    r["machine"]["topology"] = machine.platform.topology.describe();
  if (!machine.platform.simgrid_xml.empty())
    r["machine"]["simgrid_xml"] = {
        {"file", machine.platform.simgrid_xml},
        {"hosts", machine.platform.xml_hosts.size()},
        {"first_host", machine.platform.xml_hosts.front()},
        {"last_host", machine.platform.xml_hosts.back()},
        {"compute", machine.platform.charged_speed_flops > 0 ? "host-speed" : "calibration"}};
  const sim::NoiseSpec& nz = machine.platform.noise;
  r["machine"]["noise_parameters"] = {{"detour_period_s", nz.detour_period_s},
                                      {"detour_duration_s", nz.detour_duration_s},
                                      {"compute_jitter", nz.compute_jitter},
                                      {"message_jitter_s", nz.message_jitter_s}};
  const sim::ProtocolSpec& mpi = machine.platform.mpi;
  if (mpi.ideal)
    r["machine"]["mpi"] = "ideal";
  else
    r["machine"]["mpi"] = {{"overhead_s", mpi.overhead_s},
                           {"eager_threshold_bytes", mpi.eager_threshold_bytes},
                           {"control_bytes", mpi.control_bytes}};
  nlohmann::json costs;
  for (const std::string& name : sim::all_cost_parameter_names()) {
    sim::CostModel copy = machine.calibration.costs;
    costs[name] = sim::cost_parameter(copy, name);
  }
  r["machine"]["costs_s"] = costs;
  return r["machine"];
}

} // namespace

nlohmann::json to_json(const ScenarioResults& results) {
  nlohmann::json r;
  r["scenario"] = results.scenario;
  r["code_version"] = code_version();
  r["machine"] = machine_document(results);
  r["cases"] = nlohmann::json::array();
  for (const CaseResult& c : results.cases)
    r["cases"].push_back(to_json(c));
  r["wall_s"] = results.wall_s;
  return r;
}

ScenarioResults run_scenario(const Scenario& sc, const RunOptions& o) {
  // Ctrl-C or SIGTERM at any phase (rendering, preparing, simulating) stops the run between two
  // steps with Interrupted: no result is written, every finished cache entry stays usable
  const StopOnSignal stop;
  const auto t0 = std::chrono::steady_clock::now();
  const MachineSpec machine = resolve_machine(sc, o.overrides);
  const std::vector<std::string>& methods = o.methods.empty() ? sc.run.methods : o.methods;
  for (int n : sc.run.n)
    check_fits(machine, n, sc.run.processors_per_node);
  for (const std::string& m : methods)
    for (int n : sc.run.n)
      make_schedule(method_by_name(m).schedule, {sc.scene.width, sc.scene.height, n, rank_order()});
  if (o.per_process) render_scenario(sc, o, methods); // the forked path renders what it lacks

  std::size_t done = 0, total = 0;
  auto progress = [&] {
    ++done;
    if (!o.quiet && (done % 10 == 0 || done == total))
      fmt::print(stderr, "simulated {}/{} cases\n", done, total);
  };
  auto grouped = o.per_process ? run_cases_per_process(sc, o, machine, methods, progress, total)
                               : run_cases_forked(sc, o, machine, methods, progress, total);

  ScenarioResults r;
  r.scenario = sc.path;
  r.machine = machine;
  r.crosstraffic = sc.run.crosstraffic;
  r.precision = sc.run.precision;
  r.processors_per_node = sc.run.processors_per_node;
  for (int n : sc.run.n)
    for (const std::string& m : methods)
      r.cases.push_back(aggregate_case(sc, machine, grouped[{n, m}]));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  StopOnSignal::throw_if_received(); // a signal in the last step still stops the command
  return r;
}

} // namespace sortlast::app
