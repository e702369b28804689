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
// The path every case took before fork_pool: this program run again per case (`sortlast case`),
// kept to measure the forked path against and to check that both give the same results.
std::map<std::pair<int, std::string>, std::vector<CaseDocument>>
run_cases_per_process(const Scenario& sc, const RunOptions& o,
                      const std::vector<std::string>& methods,
                      const std::function<void()>& progress, std::size_t& total) {
  const int views = sc.scene.sweep.views;
  const std::string tmp_dir =
      (std::filesystem::path(o.cache.directory) / fmt::format("run-{}", ::getpid())).string();
  std::filesystem::create_directories(tmp_dir);
  struct Job {
    std::string method;
    int n, view;
    std::string out;
  };
  std::vector<Job> jobs;
  std::vector<ChildJob> children;
  for (int n : sc.run.n)
    for (const std::string& m : methods)
      for (int v = 0; v < views; ++v) {
        Job j{m, n, v, fmt::format("{}/{}-{}-{}.json", tmp_dir, m, n, v)};
        ChildJob c;
        c.label = fmt::format("{} n={} view={}", m, n, v);
        c.args = {"case",   sc.path,           "--method", m,     "--n",         std::to_string(n),
                  "--view", std::to_string(v), "--out",    j.out, "--cache-dir", o.cache.directory};
        if (!o.overrides.model.empty()) c.args.insert(c.args.end(), {"--model", o.overrides.model});
        if (!o.overrides.platform.empty())
          c.args.insert(c.args.end(), {"--platform", o.overrides.platform});
        if (!o.overrides.costs.empty()) c.args.insert(c.args.end(), {"--costs", o.overrides.costs});
        if (!o.overrides.noise.empty()) c.args.insert(c.args.end(), {"--noise", o.overrides.noise});
        if (o.overrides.seeds > 0)
          c.args.insert(c.args.end(), {"--seeds", std::to_string(o.overrides.seeds)});
        if (!o.overrides.replay.empty())
          c.args.insert(c.args.end(), {"--replay", o.overrides.replay});
        jobs.push_back(j);
        children.push_back(c);
      }
  total = children.size();
  try {
    run_children(
        children, o.jobs, [&](std::size_t) { progress(); }, o.case_timeout_s);
  } catch (...) {
    std::filesystem::remove_all(tmp_dir);
    throw;
  }
  std::map<std::pair<int, std::string>, std::vector<CaseDocument>> grouped;
  try {
    for (const Job& j : jobs)
      grouped[{j.n, j.method}].push_back(read_case_document(j.out));
  } catch (...) {
    std::filesystem::remove_all(tmp_dir);
    throw;
  }
  std::filesystem::remove_all(tmp_dir);

  return grouped;
}
// Renders once, here, what the children will read from the cache: one rendering per
// decomposition the methods' schedules need (the binary tree for every power-of-two schedule
// of a power-of-two n). A view whose every case has an intact work trace in the cache is not
// even read: the cases replay their traces and never touch a pixel (a damaged trace is recorded
// again, live, so its view is rendered here first, once, not by each case's child).
void render_scenario(const Scenario& sc, const RunOptions& o,
                     const std::vector<std::string>& methods) {
  const int views = sc.scene.sweep.views;
  SceneRenderer renderer(sc.scene, o.cache);
  for (int n : sc.run.n) {
    std::set<std::string> shapes;
    for (const std::string& m : methods) {
      const CompositingTree tree = schedule_tree(method_by_name(m).schedule, n);
      if (!shapes.insert(tree.shape()).second) continue;
      for (int v = 0; v < views; ++v) {
        const bool traced =
            o.cache.enabled &&
            std::all_of(methods.begin(), methods.end(), [&](const std::string& other) {
              return schedule_tree(method_by_name(other).schedule, n).shape() != tree.shape() ||
                     trace_file_intact(trace_file(renderer, o.cache, {other, n, v}));
            });
        if (traced) continue;
        const RenderedView rv = renderer.render(tree, v);
        StopOnSignal::throw_if_received();
        if (!o.quiet && !rv.cache_hit)
          fmt::print(stderr, "rendered view {}/{} for n = {} in {:.1f} s\n", v + 1, views, n,
                     rv.volume_wall_s + rv.render_wall_s);
      }
    }
  }
}

// One forked child per case (process_pool.hpp): the scenario, schedules and work traces are
// prepared here once and inherited; each child builds its own engine.
std::map<std::pair<int, std::string>, std::vector<CaseDocument>>
run_cases_forked(const Scenario& sc, const RunOptions& o, const MachineSpec& machine,
                 const std::vector<std::string>& methods, const std::function<void()>& progress,
                 std::size_t& total) {
  const int views = sc.scene.sweep.views;
  std::map<std::pair<int, std::string>, std::vector<CaseDocument>> grouped;
  SceneRenderer renderer(sc.scene, o.cache);
  std::vector<PreparedCase> cases;
  for (int n : sc.run.n)
    for (const std::string& m : methods)
      for (int v = 0; v < views; ++v) {
        cases.push_back(prepare_case(sc, renderer, {m, n, v}, o.cache));
        StopOnSignal::throw_if_received();
      }
  total = cases.size();
  std::vector<CaseDocument> docs(cases.size());
  ForkJobs jobs;
  jobs.count = cases.size();
  jobs.work = [&](std::size_t i) {
    const auto c0 = std::chrono::steady_clock::now();
    const SimulatedCase run = simulate_prepared(sc, machine, cases[i], renderer, o.cache);
    return to_json(
               case_document(
                   cases[i].spec, run,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count()))
        .dump();
  };
  jobs.label = [&](std::size_t i) {
    return fmt::format("{} n={} view={}", cases[i].spec.method, cases[i].spec.n,
                       cases[i].spec.view);
  };
  jobs.on_done = [&](std::size_t i, std::string&& text) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(
          fmt::format("case {}: unreadable result ({})", jobs.label(i), e.what()));
    }
    docs[i] = case_document_from_json(j, jobs.label(i));
    progress();
  };
  jobs.timeout_s = o.case_timeout_s;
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
  for (const std::string& m : methods)
    for (int n : sc.run.n)
      make_schedule(method_by_name(m).schedule, {sc.scene.width, sc.scene.height, n, rank_order()});
  render_scenario(sc, o, methods);

  std::size_t done = 0, total = 0;
  auto progress = [&] {
    ++done;
    if (!o.quiet && (done % 10 == 0 || done == total))
      fmt::print(stderr, "simulated {}/{} cases\n", done, total);
  };
  auto grouped = o.per_process ? run_cases_per_process(sc, o, methods, progress, total)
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
