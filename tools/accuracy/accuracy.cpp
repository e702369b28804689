#include "tools/accuracy/accuracy.hpp"
#include "tools/store/code_version.hpp"

#include "compositing/schedules/registry.hpp"
#include "sim/analytic/analytic_model.hpp"
#include "sim/analytic/dag_model.hpp"
#include "tools/run/process_pool.hpp"
#include "tools/study/trace_io.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>

namespace sortlast::app {

namespace {
using clock = std::chrono::steady_clock;
double since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

std::string trace_path(SceneRenderer& r, const CacheOptions& cache, int n, int view,
                       const std::string& method) {
  return trace_file(r, cache, CaseSpec{method, n, view}); // the file run_case records
}

// The dag model over every view of one (method, n), from the recorded traces; `critical` gets
// the critical path of view 0 (which processors and stages set T_all).
sim::Breakdown dag_case(const Scenario& sc, SceneRenderer& r, const CacheOptions& cache,
                        const MachineSpec& m, const std::string& method, int n,
                        std::optional<std::vector<sim::CriticalStep>>& critical) {
  sim::Breakdown mean;
  const int views = sc.scene.sweep.views;
  for (int v = 0; v < views; ++v) {
    const CaseTrace t = read_trace(trace_path(r, cache, n, v, method));
    const sim::DagResult d =
        sim::dag_model(t.processors, m.platform, sc.run.processors_per_node, m.calibration.costs);
    if (v == 0) critical = d.critical_path;
    for (const sim::Breakdown& b : d.per_processor) {
      const double w = 1.0 / (double(views) * double(d.per_processor.size()));
      mean.cpy += w * b.cpy, mean.syn += w * b.syn, mean.com += w * b.com, mean.cal += w * b.cal,
          mean.fin += w * b.fin;
    }
  }
  return mean;
}

// p and measured P0 of one (method, n), means over the views' traces.
std::pair<double, double> sparsity_case(const Scenario& sc, SceneRenderer& r,
                                        const CacheOptions& cache, const std::string& method,
                                        int n) {
  double p = 0, p0 = 0;
  const int views = sc.scene.sweep.views;
  for (int v = 0; v < views; ++v) {
    const CaseTrace t = read_trace(trace_path(r, cache, n, v, method));
    p += double(t.nonblank_final) / views;
    p0 += t.nonblank_p0_mean / views;
  }
  return {p, p0};
}

std::vector<Fig11Point> fig11(const Scenario& sc, const AccuracyOptions& o) {
  SceneRenderer renderer(sc.scene, o.run.cache);
  const Method& m = method_by_name(o.fig11_method);
  std::vector<Fig11Point> out;
  const int views = sc.scene.sweep.views;
  for (int n : o.fig11_n) {
    double sent = 0, bytes = 0, p = 0, p0 = 0;
    for (int v = 0; v < views; ++v) {
      StopOnSignal::throw_if_received();
      const RenderedView rv = renderer.render(schedule_tree(m.schedule, n), v);
      std::vector<Image> dense;
      for (const SparseSubimage& s : rv.subimages) {
        dense.push_back(s.to_dense());
        p0 += double(s.nonblank()) / (double(n) * views);
      }
      const InProcessResult r = run_in_process(m, std::move(dense), rv.order);
      p += double(r.final_image.count_nonblank()) / views;
      for (const ProcessorTrace& t : r.processors)
        for (const StageRecord& st : t.stages) {
          // pixels that carry data: the non-blank ones with RLE, all footprint pixels without
          sent += double(m.codec == Codec::Rle ? st.pack.copied : st.pixels_sent()) /
                  (double(n) * views);
          bytes += double(st.bytes_sent()) / (double(n) * views);
        }
    }
    out.push_back({n, o.fig11_method, p, p0, sent, bytes,
                   n > 1 ? sim::takeuchi_nall(p, sim::p0_block_model(p, n), n) : 0.0,
                   n > 1 ? sim::takeuchi_nall(p, p0, n) : 0.0, n > 1 ? sim::ma_nall(p0, n) : 0.0});
  }
  return out;
}
} // namespace

// What a rung's prediction function gets: the scenario, the options, the resolved machine, the
// methods to predict and a renderer over the scenario's cache (traces recorded by the warm-up).
struct LadderContext {
  const Scenario& sc;
  const AccuracyOptions& o;
  const MachineSpec& machine;
  const std::vector<std::string>& methods;
  SceneRenderer& renderer;
};

namespace {

// The SimGrid rungs: the same cases under another network model (ns-3: SimGrid's packet-level
// binding, on the same platform declared as an XML <cluster>).
LadderPrediction simgrid_rung(const LadderContext& c, const std::string& network_model) {
  RunOptions run = c.o.run;
  run.overrides.model = network_model;
  run.quiet = true;
  LadderPrediction p;
  const ScenarioResults r = run_scenario(c.sc, run);
  for (const CaseResult& rc : r.cases)
    p.cases.push_back({rc.method, rc.n, rc.breakdown_ms, rc.wall_s});
  return p;
}

// The in-process rungs: one breakdown per (method, n), each timed on its own; `critical` may
// receive a critical path for the case.
template <class Model> LadderPrediction per_case_rung(const LadderContext& c, Model&& model) {
  LadderPrediction p;
  for (int n : c.sc.run.n)
    for (const std::string& method : c.methods) {
      StopOnSignal::throw_if_received();
      const auto tc = clock::now();
      std::optional<std::vector<sim::CriticalStep>> critical;
      const sim::Breakdown b = model(method, n, critical);
      p.cases.push_back({method, n, in_ms(b), since(tc), std::move(critical)});
    }
  return p;
}

// Takeuchi's closed form for N_all through the analytic cost model; `measured_p0`: P0 from the
// traces, else from the block model p n^-2/3.
LadderPrediction analytic_rung(const LadderContext& c, bool measured_p0) {
  if (!c.machine.platform.simgrid_xml.empty()) { // its network is the file's routes, not a rate
    LadderPrediction p;
    p.status = fmt::format("skipped: the closed form needs one link rate and latency ({} is a "
                           "SimGrid XML platform)",
                           c.machine.platform.name);
    return p;
  }
  return per_case_rung(
      c, [&](const std::string& method, int n, std::optional<std::vector<sim::CriticalStep>>&) {
        const auto [p, p0] = sparsity_case(c.sc, c.renderer, c.o.run.cache, method, n);
        const double P0 = measured_p0 ? p0 : sim::p0_block_model(p, n);
        return n > 1 ? sim::analytic_breakdown(sim::takeuchi_nall(p, P0, n),
                                               c.machine.calibration.costs, c.machine.platform)
                     : sim::Breakdown{};
      });
}

LadderPrediction dag_rung(const LadderContext& c) {
  if (!c.machine.platform.topology.star()) { // its routes are the star's (route_between)
    LadderPrediction p;
    p.status = fmt::format("skipped: the dag model knows the star topology only ({} is a {})",
                           c.machine.platform.name, c.machine.platform.topology.kind);
    return p;
  }
  return per_case_rung(c, [&](const std::string& method, int n,
                              std::optional<std::vector<sim::CriticalStep>>& critical) {
    return dag_case(c.sc, c.renderer, c.o.run.cache, c.machine, method, n, critical);
  });
}

} // namespace

// The ladder, fastest first: later entries are higher fidelity (the highest that ran and is
// credible is the reference where the paper has no value). The engine-free rungs, then one
// SimGrid rung per network model (sim/model/network_model_list.def).
const std::vector<LadderModel>& ladder() {
  static const std::vector<LadderModel> table = [] {
    std::vector<LadderModel> rungs{
        {"analytic-p0model",
         "Takeuchi's closed form, P0 from the block model p n^-2/3 (p from the traces)",
         [](const LadderContext& c) { return analytic_rung(c, false); }},
        {"analytic", "Takeuchi's closed form, P0 measured in the traces",
         [](const LadderContext& c) { return analytic_rung(c, true); }},
        {"dag",
         "the work traces on a contention-free dependency graph (with its critical path); ideal "
         "MPI protocol and no noise: it does not model the platform's [mpi] or [noise]",
         [](const LadderContext& c) { return dag_rung(c); }},
    };
    for (const sim::NetworkModelInfo& m : sim::network_models())
      rungs.push_back({m.rung, m.summary, [m](const LadderContext& c) {
                         if (!m.may_abort) return simgrid_rung(c, m.name);
                         try {
                           return simgrid_rung(c, m.name);
                         } catch (const Interrupted&) {
                           throw; // Ctrl-C stops the ladder, not one rung
                         } catch (const std::exception& e) {
                           // a model known to abort fails its rung; anything else is a real
                           // error (the other rungs let theirs through)
                           LadderPrediction p;
                           p.status = fmt::format("failed: {}", e.what());
                           return p;
                         }
                       }});
    return rungs;
  }();
  return table;
}

const std::vector<std::string>& ladder_models() {
  static const std::vector<std::string> models = [] {
    std::vector<std::string> names;
    for (const LadderModel& m : ladder())
      names.push_back(m.name);
    return names;
  }();
  return models;
}

const LadderModel& ladder_model(const std::string& name) {
  for (const LadderModel& m : ladder())
    if (m.name == name) return m;
  throw std::invalid_argument(fmt::format("--models: unknown model '{}': expected some of {}", name,
                                          fmt::join(ladder_models(), ", ")));
}

namespace {
// ns-3 is known to be fragile here (TCP connection set-up, slow start, a bus model of the
// cluster): say plainly when it disagrees with the flow models by more than a factor of 3,
// and keep it out of the role of reference.
void check_ns3_against_cm02(std::vector<LadderRow>& rows) {
  const LadderRow* cm02 = nullptr;
  for (const LadderRow& r : rows)
    if (r.model == "simgrid-CM02") cm02 = &r;
  for (LadderRow& r : rows) {
    const auto& cases = r.prediction.cases;
    if (r.model != "ns3" || cases.empty() || !cm02) continue;
    double worst = 1;
    for (std::size_t i = 0; i < cases.size() && i < cm02->prediction.cases.size(); ++i) {
      const double a = cases[i].breakdown_ms.all(),
                   b = cm02->prediction.cases[i].breakdown_ms.all();
      if (a > 0 && b > 0) worst = std::max(worst, std::max(a / b, b / a));
    }
    r.ratio_to_cm02_worst = worst;
    r.credible = worst <= 3.0;
    if (worst > 3.0)
      r.prediction.status =
          fmt::format("NOT CREDIBLE: up to {:.0f} x the CM02 time for the same trace "
                      "(packet-level TCP on SimGrid's ns-3 cluster mapping)",
                      worst);
  }
}

// Errors: against the paper where it has the case, else against the highest rung of the
// ladder that produced credible numbers.
void add_errors(std::vector<LadderRow>& rows, const std::optional<ReferenceTable>& paper) {
  const LadderRow* best = nullptr;
  auto rung = [](const LadderRow& r) {
    const auto& l = ladder_models();
    return std::find(l.begin(), l.end(), r.model) - l.begin();
  };
  for (const LadderRow& r : rows)
    if (!r.prediction.cases.empty() && r.credible.value_or(true) &&
        (!best || rung(r) > rung(*best)))
      best = &r;
  for (LadderRow& r : rows) {
    double sum = 0;
    int count = 0;
    for (LadderCase& c : r.prediction.cases) {
      double ref = std::nan("");
      std::string against;
      if (paper && paper->n == c.n && paper->rows.count(c.method)) {
        ref = paper->rows.at(c.method).all;
        against = "paper";
      } else if (best) {
        for (const LadderCase& bc : best->prediction.cases)
          if (bc.method == c.method && bc.n == c.n) ref = bc.breakdown_ms.all();
        against = best->model;
      }
      // n = 1 composites nothing: a model that also gives 0 is exact, not undefined
      const double got = c.breakdown_ms.all();
      c.error_vs_reference = ref > 0 ? got / ref - 1.0 : ref == 0 && got == 0 ? 0.0 : std::nan("");
      c.reference = against;
      if (std::isfinite(c.error_vs_reference)) sum += std::fabs(c.error_vs_reference), ++count;
    }
    r.mean_abs_error = count ? sum / count : std::nan("");
  }
}

nlohmann::json to_json(const LadderCase& c) {
  nlohmann::json j{{"method", c.method},
                   {"n", c.n},
                   {"breakdown_ms", c.breakdown_ms},
                   {"wall_s", c.wall_s},
                   {"error_vs_reference", c.error_vs_reference},
                   {"reference", c.reference}};
  if (c.critical_path_view0) {
    j["critical_path_view0"] = nlohmann::json::array();
    for (const sim::CriticalStep& s : *c.critical_path_view0)
      j["critical_path_view0"].push_back({{"rank", s.rank},
                                          {"stage", s.stage},
                                          {"phase", s.phase},
                                          {"start_ms", s.start * 1e3},
                                          {"end_ms", s.end * 1e3}});
  }
  return j;
}
} // namespace

nlohmann::json to_json(const AccuracyReport& a) {
  nlohmann::json out;
  out["scenario"] = a.scenario;
  out["code_version"] = code_version();
  out["platform"] = a.platform;
  out["calibration_file"] = a.calibration_file;
  out["machine"] = a.machine;
  out["machine_warnings"] = a.warnings;
  if (!a.reference.empty()) out["reference"] = a.reference;
  out["models"] = nlohmann::json::array();
  for (const LadderRow& r : a.models) {
    nlohmann::json row{{"model", r.model}, {"wall_s", r.wall_s}};
    row["cases"] = nlohmann::json::array();
    for (const LadderCase& c : r.prediction.cases)
      row["cases"].push_back(to_json(c));
    if (!r.prediction.status.empty()) row["status"] = r.prediction.status;
    if (r.ratio_to_cm02_worst) row["ratio_to_cm02_worst"] = *r.ratio_to_cm02_worst;
    if (r.credible) row["credible"] = *r.credible;
    row["mean_abs_error"] = r.mean_abs_error;
    out["models"].push_back(row);
  }
  out["fig11"] = a.fig11;
  return out;
}

AccuracyReport run_accuracy(const Scenario& sc, const AccuracyOptions& o) {
  const StopOnSignal stop; // a signal stops the ladder between two steps (process_pool.hpp)
  const std::vector<std::string> names = o.models.empty() ? ladder_models() : o.models;
  std::vector<const LadderModel*> models;
  models.reserve(names.size());
  for (const std::string& m : names)
    models.push_back(&ladder_model(m));
  const MachineSpec machine = resolve_machine(sc, o.run.overrides);
  const std::vector<std::string>& methods = o.run.methods.empty() ? sc.run.methods : o.run.methods;

  // Warm-up, not timed: render and record the work traces every model below reads.
  RunOptions warm = o.run;
  warm.overrides.model = "CM02";
  warm.quiet = true;
  run_scenario(sc, warm);

  SceneRenderer renderer(sc.scene, o.run.cache);
  const LadderContext context{sc, o, machine, methods, renderer};
  AccuracyReport report{sc.path,
                        machine.platform.name,
                        machine.calibration.file,
                        o.reference ? o.reference->file : std::string(),
                        {},
                        {},
                        machine_line(machine),
                        machine.warnings};
  for (const LadderModel* model : models) {
    StopOnSignal::throw_if_received();
    LadderRow row;
    row.model = model->name;
    const auto t0 = clock::now();
    try {
      row.prediction = model->predict(context);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::runtime_error& e) { // say which rung: "case ... timed out" alone does not
      throw std::runtime_error(fmt::format("rung {}: {}", model->name, e.what()));
    }
    row.wall_s = since(t0);
    report.models.push_back(std::move(row));
  }
  check_ns3_against_cm02(report.models);
  add_errors(report.models, o.reference);
  report.fig11 = fig11(sc, o);
  StopOnSignal::throw_if_received(); // a signal in the last step still stops the command
  return report;
}

std::string format_accuracy(const AccuracyReport& a) {
  std::vector<const LadderRow*> rows;
  for (const LadderRow& r : a.models)
    rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(),
                   [](const LadderRow* x, const LadderRow* y) { return x->wall_s < y->wall_s; });
  std::string s =
      fmt::format("accuracy of {} on {} (errors of T_all against {}), fastest first\n", a.scenario,
                  a.platform, !a.reference.empty() ? "the paper" : "the highest model that ran");
  s += fmt::format("{:<18} {:>10} {:>12}   T_all per case, ms (error)\n", "model", "wall s",
                   "mean |err|");
  for (const LadderRow* r : rows) {
    s += fmt::format("{:<18} {:>10.3f} ", r->model, r->wall_s);
    if (r->prediction.cases.empty()) {
      s += fmt::format("{:>12}   {}\n", "-", r->prediction.status);
      continue;
    }
    if (!r->prediction.status.empty())
      s += fmt::format("{:>12}   {}\n{:<29} ", "", r->prediction.status, "");
    s += fmt::format("{:>11.0f}%  ", 100 * r->mean_abs_error);
    for (const LadderCase& c : r->prediction.cases)
      s += fmt::format(" {} {:.1f} ({:+.0f}%)", c.method, c.breakdown_ms.all(),
                       100 * c.error_vs_reference);
    s += "\n";
  }
  s += "\nFig. 11: pixels sent per processor, measured vs models (" + a.fig11[0].method + ")\n";
  s += fmt::format("{:>5} {:>12} {:>14} {:>16} {:>10}\n", "n", "measured", "Takeuchi p0=pn^-2/3",
                   "Takeuchi p0 meas.", "Ma");
  for (const Fig11Point& f : a.fig11)
    s += fmt::format("{:>5} {:>12.0f} {:>14.0f} {:>16.0f} {:>10.0f}\n", f.n, f.nall_measured,
                     f.nall_takeuchi_p0_model, f.nall_takeuchi_p0_measured, f.nall_ma);
  return s;
}

} // namespace sortlast::app
