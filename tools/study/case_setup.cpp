#include "tools/study/case_setup.hpp"

#include "compositing/schedules/registry.hpp"
#include "tools/study/trace_io.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <string>

namespace sortlast::app {

MachineSpec resolve_machine(const Scenario& sc, const RunOverrides& ov) {
  MachineSpec m;
  m.platform = sim::load_platform(ov.platform.empty() ? sc.run.platform : ov.platform,
                                  sc.run.platform_dir, ov.platform_patch.get());
  const std::string costs = !ov.costs.empty()       ? ov.costs
                            : !sc.run.costs.empty() ? sc.run.costs
                                                    : m.platform.calibration;
  if (costs.empty())
    throw std::runtime_error(fmt::format(
        "{}: no calibration file (set platform.calibration or run.costs)", m.platform.file));
  m.calibration = sim::load_calibration(costs);
  if (m.calibration.network && m.calibration.network->platform == m.platform.name) {
    auto patched = [&](const char* key) {
      return ov.platform_patch && (*ov.platform_patch)["network"][key].node() != nullptr;
    };
    if (!patched("latency_s")) m.platform.latency_s = m.calibration.network->latency_s;
    if (!patched("bandwidth_Bps")) m.platform.bandwidth_Bps = m.calibration.network->bandwidth_Bps;
  }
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
  return m;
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
    throw std::invalid_argument(
        fmt::format("method {}, n = {}: {}", spec.method, spec.n, e.what()));
  }
}

std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec, const CompositingTree& tree) {
  return renderer.cache_key(tree, spec.view) + " method=" + spec.method +
         " trace=" + std::to_string(kTraceSchema) + " kernels=" + std::to_string(kKernelVersion);
}
std::string trace_file_for(const CacheOptions& cache, const std::string& key) {
  return (std::filesystem::path(cache.directory) /
          fmt::format("{:016x}.trace.json", fnv1a64(key.data(), key.size())))
      .string();
}

std::string trace_key(SceneRenderer& renderer, const CaseSpec& spec) {
  return trace_key(renderer, spec, schedule_tree(method_by_name(spec.method).schedule, spec.n));
}

std::string trace_file(SceneRenderer& renderer, const CacheOptions& cache, const CaseSpec& spec) {
  return trace_file_for(cache, trace_key(renderer, spec));
}

nlohmann::json case_document(const CaseSpec& spec,
                             const std::vector<std::vector<sim::Breakdown>>& seeds,
                             const std::vector<std::vector<std::uint64_t>>& bytes_per_round,
                             const CaseTrace& trace, bool replayed, double wall_s) {
  nlohmann::json j;
  j["schema"] = kCaseSchema;
  j["method"] = spec.method;
  j["n"] = spec.n;
  j["view"] = spec.view;
  // per processor: the mean over the seeds; per seed: the mean over the processors
  auto to_json = [](const double(&ms)[6]) {
    nlohmann::json o;
    for (int i = 0; i < 6; ++i)
      o[kBreakdownParts[i]] = ms[i];
    return o;
  };
  auto parts_ms = [](const sim::Breakdown& b, double(&ms)[6]) {
    const double v[6] = {b.cpy, b.syn, b.com, b.cal, b.fin, b.all()};
    for (int i = 0; i < 6; ++i)
      ms[i] = v[i] * 1e3;
  };
  nlohmann::json per_proc = nlohmann::json::array();
  for (std::size_t r = 0; r < seeds.front().size(); ++r) {
    double mean[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& seed : seeds) {
      double ms[6];
      parts_ms(seed[r], ms);
      for (int i = 0; i < 6; ++i)
        mean[i] += seeds.size() == 1 ? ms[i] : ms[i] / double(seeds.size());
    }
    per_proc.push_back(to_json(mean));
  }
  nlohmann::json per_seed = nlohmann::json::array();
  for (const auto& seed : seeds) {
    double mean[6] = {0, 0, 0, 0, 0, 0};
    for (const sim::Breakdown& b : seed) {
      double ms[6];
      parts_ms(b, ms);
      for (int i = 0; i < 6; ++i)
        mean[i] += ms[i] / double(seed.size());
    }
    per_seed.push_back(to_json(mean));
  }
  j["seeds"] = seeds.size();
  j["breakdown_ms_per_seed"] = per_seed;
  j["breakdown_ms_per_proc"] = per_proc;
  j["bytes_per_round_per_proc"] = bytes_per_round;
  std::uint64_t traced = 0, simulated = 0;
  for (std::size_t k = 0; k < bytes_per_round.size(); ++k)
    for (std::size_t r = 0; r < bytes_per_round[k].size(); ++r) {
      simulated += bytes_per_round[k][r];
      traced += trace.processors[r].stages[k].bytes_sent();
    }
  j["bytes_sent_total"] = simulated;
  j["bytes_counted_total"] = traced; // from the kernels' counters: must equal the simulated bytes
  j["image_max_abs_error"] = trace.image_max_abs_error;
  j["nonblank_final"] = trace.nonblank_final;
  j["nonblank_p0_mean"] = trace.nonblank_p0_mean;
  j["trace_replayed"] = replayed;
  j["wall_s"] = wall_s;
  return j;
}

void check_case_result(const nlohmann::json& j, const std::string& where) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(fmt::format("{}: case file {}", where, what));
  };
  if (!j.is_object()) fail("is not a JSON object");
  const nlohmann::json* schema = j.contains("schema") ? &j["schema"] : nullptr;
  if (!schema || !schema->is_number_integer() || schema->get<long long>() != kCaseSchema)
    fail(fmt::format("has schema {}, expected {} (written by another version of sortlast: "
                     "run the case again)",
                     !schema ? std::string("1 (no \"schema\" field)") : schema->dump(),
                     kCaseSchema));
  for (const char* key :
       {"method", "n", "view", "breakdown_ms_per_proc", "seeds", "breakdown_ms_per_seed",
        "bytes_per_round_per_proc", "bytes_sent_total", "bytes_counted_total",
        "image_max_abs_error", "nonblank_final", "nonblank_p0_mean", "wall_s"})
    if (!j.contains(key)) fail(fmt::format("has no \"{}\"", key));
  const nlohmann::json& procs = j["breakdown_ms_per_proc"];
  if (!procs.is_array() || procs.empty()) fail("has no processors in \"breakdown_ms_per_proc\"");
  if (!j["n"].is_number_integer() ||
      j["n"].get<long long>() != static_cast<long long>(procs.size()))
    fail(fmt::format("has n = {} but {} processors in \"breakdown_ms_per_proc\"", j["n"].dump(),
                     procs.size()));
  for (std::size_t r = 0; r < procs.size(); ++r)
    for (const char* part : kBreakdownParts)
      if (!procs[r].is_object() || !procs[r].contains(part) || !procs[r][part].is_number())
        fail(fmt::format("has no number \"{}\" in breakdown_ms_per_proc[{}]", part, r));
  const nlohmann::json& rounds = j["bytes_per_round_per_proc"];
  if (!rounds.is_array()) fail("has no list \"bytes_per_round_per_proc\"");
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    if (!rounds[k].is_array() || rounds[k].size() != procs.size())
      fail(fmt::format("bytes_per_round_per_proc[{}] is not a list of {} processors' bytes", k,
                       procs.size()));
    for (const auto& x : rounds[k])
      if (!x.is_number()) fail(fmt::format("bytes_per_round_per_proc[{}] holds a non-number", k));
  }
}

nlohmann::json read_case_result(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the case file", path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: case file is not valid JSON ({})", path, e.what()));
  }
  check_case_result(j, path);
  return j;
}

namespace {
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return v.empty() ? 0 : s / double(v.size());
}
} // namespace

namespace {
// The spread over the noise draws: per seed the mean over views (and processors); the sample
// standard deviation of those per part (0 for one seed).
nlohmann::json seed_spread_ms(const std::vector<nlohmann::json>& views, std::size_t seeds) {
  const nlohmann::json& first = views.front();
  std::vector<std::array<double, 6>> per_seed(seeds, std::array<double, 6>{});
  for (const nlohmann::json& v : views) {
    const auto& draws = v.at("breakdown_ms_per_seed");
    if (draws.size() != seeds)
      throw std::runtime_error(fmt::format("{} n = {}: views disagree on the number of seeds",
                                           first["method"].get<std::string>(), first["n"].dump()));
    for (std::size_t k = 0; k < seeds; ++k)
      for (int i = 0; i < 6; ++i)
        per_seed[k][static_cast<std::size_t>(i)] +=
            draws[k].at(kBreakdownParts[i]).get<double>() / double(views.size());
  }
  nlohmann::json bstd_ms;
  for (int i = 0; i < 6; ++i) {
    double m = 0, var = 0;
    for (const auto& x : per_seed)
      m += x[static_cast<std::size_t>(i)] / double(seeds);
    for (const auto& x : per_seed)
      var += (x[static_cast<std::size_t>(i)] - m) * (x[static_cast<std::size_t>(i)] - m);
    bstd_ms[kBreakdownParts[i]] = seeds > 1 ? std::sqrt(var / double(seeds - 1)) : 0.0;
  }
  return bstd_ms;
}

// Adds one view's per-round bytes statistics across processors (max, mean, standard
// deviation), each divided by the number of views.
void add_round_bytes(const nlohmann::json& v, std::size_t rounds, std::size_t views,
                     std::vector<double>& bmax, std::vector<double>& bmean,
                     std::vector<double>& bstd) {
  for (std::size_t k = 0; k < rounds; ++k) {
    std::vector<double> b;
    for (const auto& x : v["bytes_per_round_per_proc"][k])
      b.push_back(x.get<double>());
    const double m = mean(b);
    double var = 0, mx = 0;
    for (double x : b) {
      var += (x - m) * (x - m) / double(b.size());
      mx = std::max(mx, x);
    }
    bmax[k] += mx / double(views);
    bmean[k] += m / double(views);
    bstd[k] += std::sqrt(var) / double(views);
  }
}
} // namespace

nlohmann::json aggregate_case(const Scenario& sc, const MachineSpec& machine,
                              const std::vector<nlohmann::json>& views) {
  nlohmann::json c;
  const nlohmann::json& first = views.front();
  c["method"] = first["method"];
  c["n"] = first["n"];
  c["volume"] = sc.scene.volume;
  c["platform"] = machine.platform.name;
  c["model"] = machine.model;
  c["views"] = views.size();
  // breakdown: mean over processors, then over views; spread of T_all across processors
  double parts[6] = {0, 0, 0, 0, 0, 0};
  double all_spread = 0, error = 0, nonblank = 0, p0 = 0, wall = 0;
  int replayed = 0; // views whose work trace was replayed (the others ran the kernels)
  bool bytes_match = true;
  const std::size_t rounds = first.at("bytes_per_round_per_proc").size();
  std::vector<double> bmax(rounds, 0), bmean(rounds, 0), bstd(rounds, 0);
  nlohmann::json per_view = nlohmann::json::array();
  for (const nlohmann::json& v : views) {
    const auto& procs = v.at("breakdown_ms_per_proc");
    double lo = 1e300, hi = -1e300, view_parts[6] = {0, 0, 0, 0, 0, 0};
    for (const auto& p : procs) {
      for (int i = 0; i < 6; ++i)
        view_parts[i] += p.at(kBreakdownParts[i]).get<double>() / double(procs.size());
      lo = std::min(lo, p.at("all").get<double>());
      hi = std::max(hi, p.at("all").get<double>());
    }
    nlohmann::json vb;
    for (int i = 0; i < 6; ++i) {
      parts[i] += view_parts[i] / double(views.size());
      vb[kBreakdownParts[i]] = view_parts[i];
    }
    per_view.push_back(vb);
    all_spread = std::max(all_spread, hi - lo);
    if (v.at("bytes_per_round_per_proc").size() != rounds)
      throw std::runtime_error(fmt::format("{} n = {}: views disagree on the number of rounds",
                                           first["method"].get<std::string>(), first["n"].dump()));
    add_round_bytes(v, rounds, views.size(), bmax, bmean, bstd);
    error = std::max(error, v["image_max_abs_error"].get<double>());
    nonblank += v["nonblank_final"].get<double>() / double(views.size());
    p0 += v["nonblank_p0_mean"].get<double>() / double(views.size());
    bytes_match = bytes_match && v["bytes_sent_total"] == v["bytes_counted_total"];
    wall += v["wall_s"].get<double>();
    replayed += v.value("trace_replayed", false) ? 1 : 0;
  }
  nlohmann::json b;
  for (int i = 0; i < 6; ++i)
    b[kBreakdownParts[i]] = parts[i];
  c["breakdown_ms"] = b;
  const std::size_t seeds = first.value("seeds", std::size_t{1});
  const nlohmann::json bstd_ms = seed_spread_ms(views, seeds);
  c["breakdown_ms_std"] = bstd_ms;
  c["seeds"] = seeds;
  c["noise"] = machine.noise ? "on" : "off";
  c["breakdown_ms_per_view"] = per_view;
  c["t_all_spread_ms"] = all_spread; // max over views of (max - min) T_all across processors
  nlohmann::json st = nlohmann::json::array(); // per round (named "stages" in results files)
  for (std::size_t k = 0; k < rounds; ++k)
    st.push_back({{"bytes_max", bmax[k]}, {"bytes_mean", bmean[k]}, {"bytes_std", bstd[k]}});
  c["stages"] = st;
  c["bytes_match_counters"] = bytes_match;
  c["nonblank_final"] = nonblank;
  c["nonblank_p0_mean"] = p0;
  c["image_max_abs_error"] = error;
  c["wall_s"] = wall; // summed over the view processes
  c["views_replayed"] = replayed;
  return c;
}

} // namespace sortlast::app
