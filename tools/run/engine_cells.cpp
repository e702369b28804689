#include "tools/run/engine_cells.hpp"

#include "compositing/method.hpp"
#include "sim/simgrid/case_run.hpp"
#include "sim/simgrid/simulation.hpp"
#include "tools/run/process_pool.hpp"

#include <filesystem>
#include <fmt/format.h>

namespace sortlast::app {

struct EngineCells::Case {
  std::unique_ptr<Schedule> schedule;
  CaseTrace trace;
};

EngineCells::EngineCells(const Scenario& sc, const std::vector<std::string>& methods, int n,
                         const CacheOptions& cache)
    : scenario_(sc), methods_(methods), n_(n), views_(sc.scene.sweep.views) {
  SceneRenderer renderer(sc.scene, cache);
  for (const std::string& m : methods) {
    std::vector<Case> per_view;
    for (int v = 0; v < views_; ++v) {
      const CaseSpec spec{m, n, v};
      Case c;
      c.schedule = case_schedule(sc, renderer, method_by_name(m), spec);
      const std::string file = trace_file(renderer, cache, spec);
      if (!std::filesystem::exists(file))
        throw MissingTrace(fmt::format(
            "{} n = {} view {}: no work trace in {} (run the scenario first)", m, n, v, file));
      try {
        c.trace = read_trace(file);
      } catch (const std::runtime_error& e) { // damaged: recorded again, like a missing one
        throw MissingTrace(fmt::format("{} n = {} view {}: {}", m, n, v, e.what()));
      }
      if (c.trace.processors.size() != static_cast<std::size_t>(n))
        throw std::runtime_error(fmt::format("{}: a trace of {} processors, expected {}", file,
                                             c.trace.processors.size(), n));
      per_view.push_back(std::move(c));
    }
    cases_.push_back(std::move(per_view));
  }
}

EngineCells::~EngineCells() = default;

const CaseTrace& EngineCells::trace(std::size_t method, int view) const {
  return cases_.at(method).at(static_cast<std::size_t>(view)).trace;
}

std::vector<std::vector<sim::Breakdown>>
EngineCells::evaluate(const MachineSpec& machine, const std::vector<std::size_t>& which) const {
  const nlohmann::json j = in_child([&] {
    MachineSpec quiet = machine;
    quiet.noise = false;
    sim::SimulationConfig config = simulation_config(scenario_, quiet);
    std::vector<const Schedule*> schedules;
    for (std::size_t m : which)
      for (const Case& c : cases_.at(m))
        schedules.push_back(c.schedule.get());
    config.network_update = sim::network_update_for(schedules);
    sim::Simulation simulation(config, n_);
    nlohmann::json out = nlohmann::json::array();
    for (std::size_t m : which) {
      nlohmann::json views = nlohmann::json::array();
      for (const Case& c : cases_.at(m)) {
        const auto timelines = sim::run_replay(simulation, *c.schedule, c.trace.processors);
        double b[5] = {0, 0, 0, 0, 0};
        for (const sim::Breakdown& p : sim::breakdowns(timelines)) {
          const double parts[5] = {p.cpy, p.syn, p.com, p.cal, p.fin};
          for (int i = 0; i < 5; ++i)
            b[i] += parts[i] / double(timelines.size());
        }
        views.push_back({b[0], b[1], b[2], b[3], b[4]});
      }
      out.push_back(views);
    }
    return out;
  });
  if (j.is_object() && j.contains("error"))
    throw std::runtime_error("engine evaluation: " + j["error"].get<std::string>());
  std::vector<std::vector<sim::Breakdown>> result;
  for (const auto& views : j) {
    std::vector<sim::Breakdown> bs;
    for (const auto& v : views)
      bs.push_back({v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>(),
                    v[4].get<double>()});
    result.push_back(bs);
  }
  return result;
}

sim::Breakdown mean_breakdown(const std::vector<sim::Breakdown>& views) {
  sim::Breakdown m;
  for (const sim::Breakdown& b : views) {
    const double w = 1.0 / double(views.size());
    m.cpy += w * b.cpy;
    m.syn += w * b.syn;
    m.com += w * b.com;
    m.cal += w * b.cal;
    m.fin += w * b.fin;
  }
  return m;
}

} // namespace sortlast::app
