#include "tools/study/case_setup.hpp"

#include <algorithm>

#include "compositing/schedules/registry.hpp"
#include "tools/study/trace_io.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <string>

namespace sortlast::app {

namespace {
std::string megabytes(double Bps) {
  return fmt::format("{:.1f} MB/s", Bps / 1e6);
}
std::string microseconds(double s) {
  return fmt::format("{:.2f} us", s * 1e6);
}

// The network values rule. A calibration's fitted network (its [network_override]) exists for
// one platform, the one it was fitted on; every other platform has only its datasheet values.
// A what-if that compares platforms must therefore take the datasheet values everywhere, the
// fitted platform included, or it compares a fitted Myrinet with a datasheet Ethernet. So:
// - "auto" (the default): the scenario's own platform takes the fitted network (reproducing
//   the calibration); a run made a what-if by --platform, or a sweep with a platform axis,
//   takes every platform's datasheet values;
// - "fitted": the fitted network wherever the calibration has one for the platform;
// - "datasheet": the platform file's values always.
// A sweep point's network.latency_s or network.bandwidth_Bps wins over both.
void apply_network_values(const Scenario& sc, const RunOverrides& ov, MachineSpec& m) {
  m.datasheet_bandwidth_Bps = m.platform.bandwidth_Bps;
  m.datasheet_latency_s = m.platform.latency_s;
  const std::string asked = !ov.network_values.empty() ? ov.network_values : sc.run.network_values;
  const bool whatif = !ov.platform.empty() || ov.platform_whatif;
  m.network_values = asked == "auto" ? (whatif ? "datasheet" : "fitted") : asked;
  const std::string datasheet = fmt::format("datasheet, {}", m.platform.file);
  m.bandwidth_source = m.latency_source = datasheet;
  const toml::table* patch =
      ov.platform_patch ? ov.platform_patch->get_as<toml::table>("network") : nullptr;
  const bool latency_patched = patch && patch->contains("latency_s");
  const bool bandwidth_patched = patch && patch->contains("bandwidth_Bps");
  const std::optional<sim::NetworkOverride>& fit = m.calibration.network;
  const bool fit_here = fit && fit->platform == m.platform.name;
  if (fit_here && m.network_values == "fitted") {
    const std::string fitted = fmt::format("fitted, {}", m.calibration.file);
    m.platform.latency_s = fit->latency_s;
    m.platform.bandwidth_Bps = fit->bandwidth_Bps;
    m.latency_source = m.bandwidth_source = fitted;
  } else if (fit_here && !(latency_patched && bandwidth_patched)) {
    m.warnings.push_back(fmt::format(
        "warning: {}'s fitted network for {} ({}, {}) is not used: {} takes its datasheet "
        "values ({}, {}){}",
        m.calibration.file, fit->platform, megabytes(fit->bandwidth_Bps),
        microseconds(fit->latency_s), m.platform.name, megabytes(m.platform.bandwidth_Bps),
        microseconds(m.platform.latency_s),
        asked != "auto"      ? ""
        : ov.platform_whatif ? " so that the sweep's platforms compare like with like "
                               "(run.network_values = \"fitted\" to use it)"
                             : " so that platforms compare like with like (--network-values "
                               "fitted to use it)"));
  }
  const std::string fitted_on = !m.calibration.platform.empty() ? m.calibration.platform
                                : fit                           ? fit->platform
                                                                : std::string();
  if (!fitted_on.empty() && fitted_on != m.platform.name)
    m.warnings.push_back(fmt::format(
        "warning: {} was fitted on {}, applied to {}: its compute costs, of {}, carry over{}",
        m.calibration.file, fitted_on, m.platform.name,
        m.calibration.compute_host.empty() ? "its CPU" : m.calibration.compute_host,
        fit ? fmt::format(", its fitted network does not ({} runs at its datasheet values)",
                          m.platform.name)
            : ""));
  // a sweep point's values (already in the loaded platform) win over the fitted ones
  if (latency_patched) {
    m.platform.latency_s = m.datasheet_latency_s;
    m.latency_source = "sweep point";
  }
  if (bandwidth_patched) {
    m.platform.bandwidth_Bps = m.datasheet_bandwidth_Bps;
    m.bandwidth_source = "sweep point";
  }
}
} // namespace

std::string machine_line(const MachineSpec& m) {
  const sim::PlatformSpec& p = m.platform;
  auto value = [](const std::string& v, const std::string& source, const std::string& datasheet) {
    if (source == "sweep point") return std::string("swept (each point's)");
    return source.rfind("fitted", 0) == 0
               ? fmt::format("{} ({}; datasheet {})", v, source, datasheet)
               : fmt::format("{} ({})", v, source);
  };
  std::string topology =
      p.topology.star() ? fmt::format("star, {} backbone", p.backbone) : p.topology.kind;
  if (!p.simgrid_xml.empty())
    topology = fmt::format("SimGrid XML {}, {} hosts", p.simgrid_xml, p.xml_hosts.size());
  const std::string host =
      m.calibration.compute_host.empty() ? std::string() : ", " + m.calibration.compute_host;
  const std::string protocol =
      p.mpi.ideal ? std::string("ideal")
                  : fmt::format("{} per message, eager up to {} B", microseconds(p.mpi.overhead_s),
                                p.mpi.eager_threshold_bytes);
  return fmt::format(
      "machine: {} ({}), {}; bandwidth {}, latency {}; costs {}{}; model {}; "
      "MPI protocol {}; noise {}",
      p.name, p.file, topology,
      value(megabytes(p.bandwidth_Bps), m.bandwidth_source, megabytes(m.datasheet_bandwidth_Bps)),
      value(microseconds(p.latency_s), m.latency_source, microseconds(m.datasheet_latency_s)),
      m.calibration.file, host, m.model, protocol,
      m.noise ? fmt::format("on ({} seed{})", m.seeds, m.seeds == 1 ? "" : "s")
              : std::string("off"));
}

MachineSpec resolve_machine(const Scenario& sc, const RunOverrides& ov) {
  MachineSpec m;
  m.platform = sim::load_platform(ov.platform.empty() ? sc.run.platform : ov.platform,
                                  sc.run.platform_dir, ov.platform_patch.get());
  // [run.hosts] and run.compute, also when --platform names another file than the scenario
  if (!sc.run.hosts.empty()) {
    if (m.platform.simgrid_xml.empty())
      throw std::runtime_error(
          fmt::format("{}: run.hosts: only for a SimGrid XML platform, not {} ({})", sc.path,
                      m.platform.name, m.platform.file));
    try {
      sim::select_xml_hosts(m.platform, sc.run.hosts);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(fmt::format("{}: run.hosts: {}", sc.path, e.what()));
    }
  }
  if (sc.run.compute == "host-speed") {
    if (!(m.platform.xml_reference_speed_flops > 0))
      throw std::runtime_error(fmt::format(
          "{}: run.compute = \"host-speed\": {} has no sortlast.calibration_host_speed_flops "
          "property",
          sc.path, m.platform.file));
    m.platform.charged_speed_flops = m.platform.xml_reference_speed_flops;
  }
  const std::string costs = !ov.costs.empty()       ? ov.costs
                            : !sc.run.costs.empty() ? sc.run.costs
                                                    : m.platform.calibration;
  if (costs.empty())
    throw std::runtime_error(fmt::format(
        "{}: no calibration file (set {} or run.costs)", m.platform.file,
        m.platform.simgrid_xml.empty() ? "platform.calibration"
                                       : "the platform's property sortlast.calibration"));
  m.calibration = sim::load_calibration(costs);
  apply_network_values(sc, ov, m);
  for (const auto& [name, value] : ov.cost_values)
    sim::cost_parameter(m.calibration.costs, name) = value;
  m.model = sim::check_network_model(ov.model.empty() ? sc.run.model : ov.model);
  if (m.model == "ns-3" && !m.platform.topology.star()) // before anything is rendered
    throw std::invalid_argument(fmt::format(
        "the ns-3 model runs the star topology only (platform {} is a {}): use CM02, LV08 or SMPI",
        m.platform.name, m.platform.topology.kind));
  if (!ov.noise.empty() && ov.noise != "on" && ov.noise != "off")
    throw std::invalid_argument(fmt::format("--noise {}: expected on or off", ov.noise));
  m.noise = ov.noise.empty() ? sc.run.noise : ov.noise == "on";
  m.seeds = ov.seeds > 0 ? ov.seeds : sc.run.seeds;
  if (m.noise && !m.platform.noise.any())
    throw std::invalid_argument(fmt::format(
        "noise = \"on\" but {} has no [noise] parameters (detours or jitter)", m.platform.file));
  if (!m.noise) m.seeds = 1;
  m.paje = ov.paje;
  // the activity replay has no actor for a Paje trace to follow
  m.replay = !ov.replay.empty() ? sim::replay_engine_by_name(ov.replay)
             : m.paje.empty()   ? sim::ReplayEngine::Activities
                                : sim::ReplayEngine::Actors;
  return m;
}

void check_fits(const MachineSpec& machine, int n, int processors_per_node) {
  const int nodes = (n + processors_per_node - 1) / processors_per_node;
  if (nodes > machine.platform.max_nodes)
    throw std::invalid_argument(fmt::format("n = {} needs {} nodes, platform {} ({}) has {}", n,
                                            nodes, machine.platform.name, machine.platform.file,
                                            machine.platform.max_nodes));
  if (processors_per_node > machine.platform.cores_per_node)
    throw std::invalid_argument(
        fmt::format("processors_per_node = {}: the nodes of {} ({}) have {} "
                    "cores",
                    processors_per_node, machine.platform.name, machine.platform.file,
                    machine.platform.cores_per_node));
}

// The schedule of a case, for the view's order on the schedule's tree.
std::unique_ptr<Schedule> case_schedule(const Scenario& sc, SceneRenderer& renderer,
                                        const Method& method, const CaseSpec& spec) {
  try {
    return make_schedule(method.schedule, {sc.scene.width, sc.scene.height, spec.n,
                                           [&](const CompositingTree& tree) {
                                             return renderer.visibility(tree, spec.view);
                                           }});
  } catch (const std::invalid_argument& e) { // name the method and n the user wrote
    throw std::invalid_argument(fmt::format("method {}, n = {}: {}{}", spec.method, spec.n,
                                            e.what(), schedules_that_run(spec.n)));
  }
}

std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec, const CompositingTree& tree) {
  return renderer.cache_key(tree, spec.view) + " method=" + spec.method +
         " trace=" + std::to_string(kTraceSchema) + " kernels=" + std::to_string(kKernelVersion);
}
std::string trace_file_for(const CacheOptions& cache, const std::string& key) {
  return (std::filesystem::path(cache.directory) /
          fmt::format("{:016x}.trace", fnv1a64(key.data(), key.size())))
      .string();
}

std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec) {
  return trace_key(renderer, spec, schedule_tree(method_by_name(spec.method).schedule, spec.n));
}

std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec) {
  return trace_file_for(cache, trace_key(renderer, spec));
}

bool view_traced(SceneRenderer& renderer, const CacheOptions& cache,
                 const std::vector<std::string>& methods, int n, int view,
                 const std::string& shape) {
  return cache.enabled && std::all_of(methods.begin(), methods.end(), [&](const std::string& m) {
           return schedule_tree(method_by_name(m).schedule, n).shape() != shape ||
                  trace_file_intact(trace_file(renderer, cache, {m, n, view}));
         });
}

BreakdownMs in_ms(const sim::Breakdown& b) {
  return {{b.cpy * 1e3, b.syn * 1e3, b.com * 1e3, b.cal * 1e3, b.fin * 1e3, b.all() * 1e3}};
}

CaseDocument case_document(const CaseSpec& spec,
                           const std::vector<std::vector<sim::Breakdown>>& seeds,
                           const std::vector<std::vector<std::uint64_t>>& bytes_per_round,
                           const CaseTrace& trace, bool replayed, double wall_s) {
  CaseDocument d;
  d.method = spec.method;
  d.n = spec.n;
  d.view = spec.view;
  // per processor: the mean over the seeds; per seed: the mean over the processors
  for (std::size_t r = 0; r < seeds.front().size(); ++r) {
    BreakdownMs mean;
    for (const auto& seed : seeds) {
      const BreakdownMs ms = in_ms(seed[r]);
      for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
        mean[i] += seeds.size() == 1 ? ms[i] : ms[i] / double(seeds.size());
    }
    d.per_proc.push_back(mean);
  }
  for (const auto& seed : seeds) {
    BreakdownMs mean;
    for (const sim::Breakdown& b : seed) {
      const BreakdownMs ms = in_ms(b);
      for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
        mean[i] += ms[i] / double(seed.size());
    }
    d.per_seed.push_back(mean);
  }
  d.bytes_per_round_per_proc = bytes_per_round;
  for (std::size_t k = 0; k < bytes_per_round.size(); ++k)
    for (std::size_t r = 0; r < bytes_per_round[k].size(); ++r) {
      d.bytes_sent_total += bytes_per_round[k][r];
      d.bytes_counted_total += trace.processors[r].stages[k].bytes_sent();
    }
  d.image_max_abs_error = trace.image_max_abs_error;
  d.nonblank_final = trace.nonblank_final;
  d.nonblank_p0_mean = trace.nonblank_p0_mean;
  d.trace_replayed = replayed;
  d.wall_s = wall_s;
  return d;
}

namespace {
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return v.empty() ? 0 : s / double(v.size());
}

std::string case_name(const CaseDocument& d) {
  return fmt::format("{} n = {}", d.method, d.n);
}

// The spread over the noise draws: per seed the mean over views (and processors); the sample
// standard deviation of those per part (0 for one seed).
BreakdownMs seed_spread_ms(const std::vector<CaseDocument>& views, std::size_t seeds) {
  std::vector<BreakdownMs> per_seed(seeds);
  for (const CaseDocument& v : views) {
    if (v.per_seed.size() != seeds)
      throw std::runtime_error(
          fmt::format("{}: views disagree on the number of seeds", case_name(views.front())));
    for (std::size_t k = 0; k < seeds; ++k)
      for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
        per_seed[k][i] += v.per_seed[k][i] / double(views.size());
  }
  BreakdownMs spread;
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i) {
    double m = 0, var = 0;
    for (const auto& x : per_seed)
      m += x[i] / double(seeds);
    for (const auto& x : per_seed)
      var += (x[i] - m) * (x[i] - m);
    spread[i] = seeds > 1 ? std::sqrt(var / double(seeds - 1)) : 0.0;
  }
  return spread;
}

// Adds one view's per-round bytes statistics across processors (max, mean, standard
// deviation), each divided by the number of views.
void add_round_bytes(const CaseDocument& v, std::size_t views, std::vector<RoundBytes>& rounds) {
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    std::vector<double> b;
    for (std::uint64_t x : v.bytes_per_round_per_proc[k])
      b.push_back(double(x));
    const double m = mean(b);
    double var = 0, mx = 0;
    for (double x : b) {
      var += (x - m) * (x - m) / double(b.size());
      mx = std::max(mx, x);
    }
    rounds[k].bytes_max += mx / double(views);
    rounds[k].bytes_mean += m / double(views);
    rounds[k].bytes_std += std::sqrt(var) / double(views);
  }
}

// One view's breakdown: the mean over processors.
BreakdownMs view_breakdown(const CaseDocument& v) {
  BreakdownMs parts;
  for (const BreakdownMs& p : v.per_proc)
    for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
      parts[i] += p[i] / double(v.per_proc.size());
  return parts;
}
} // namespace

CaseResult aggregate_case(const Scenario& sc, const MachineSpec& machine,
                          const std::vector<CaseDocument>& views) {
  const CaseDocument& first = views.front();
  CaseResult c;
  c.method = first.method;
  c.n = first.n;
  c.volume = sc.scene.volume;
  c.platform = machine.platform.name;
  c.model = machine.model;
  c.views = views.size();
  c.stages.assign(first.bytes_per_round_per_proc.size(), RoundBytes{});
  for (const CaseDocument& v : views) {
    const BreakdownMs vb = view_breakdown(v);
    c.t_all_spread_ms = std::max(c.t_all_spread_ms, t_all_spread_ms(v));
    for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
      c.breakdown_ms[i] += vb[i] / double(views.size());
    c.breakdown_ms_per_view.push_back(vb);
    if (v.bytes_per_round_per_proc.size() != c.stages.size())
      throw std::runtime_error(
          fmt::format("{}: views disagree on the number of rounds", case_name(first)));
    add_round_bytes(v, views.size(), c.stages);
    c.image_max_abs_error = std::max(c.image_max_abs_error, v.image_max_abs_error);
    c.nonblank_final += double(v.nonblank_final) / double(views.size());
    c.nonblank_p0_mean += v.nonblank_p0_mean / double(views.size());
    c.bytes_match_counters = c.bytes_match_counters && v.bytes_sent_total == v.bytes_counted_total;
    c.wall_s += v.wall_s;
    c.views_replayed += v.trace_replayed ? 1 : 0;
  }
  c.seeds = first.per_seed.size();
  c.breakdown_ms_std = seed_spread_ms(views, c.seeds);
  c.noise = machine.noise ? "on" : "off";
  return c;
}

} // namespace sortlast::app
