#include "calibration_fit.hpp"
#include "app/code_version.hpp"

#include "atomic_file.hpp"
#include "inprocess.hpp"
#include "least_squares.hpp"
#include "network_bound.hpp"
#include "schedules/registry.hpp"

#include <fmt/format.h>
#include <sstream>
#include <toml++/toml.h>

namespace sortlast::app {

namespace {
// Mean per processor (over processors and views) of what the cost model and the network see.
struct RowFeatures {
  double scanned = 0, copied = 0, runs_encoded = 0;          // send side
  double composited = 0, runs_decoded = 0, rows_updated = 0; // receive side
  double latencies = 0, bytes = 0; // contention-free exchange: messages on the critical side, bytes
};

RowFeatures features(const Scenario& sc, SceneRenderer& renderer, const Method& m, int n) {
  RowFeatures f;
  const int views = sc.scene.sweep.views;
  for (int v = 0; v < views; ++v) {
    const RenderedView rv = renderer.render(schedule_tree(m.schedule, n), v);
    std::vector<Image> subimages;
    for (const SparseSubimage& s : rv.subimages)
      subimages.push_back(s.to_dense());
    const InProcessResult r = run_in_process(m, std::move(subimages), rv.order);
    const auto traffic = sim::round_traffic(r.processors);
    const double w = 1.0 / (double(views) * n);
    for (std::size_t p = 0; p < r.processors.size(); ++p)
      for (std::size_t k = 0; k < r.processors[p].stages.size(); ++k) {
        const StageRecord& s = r.processors[p].stages[k];
        f.scanned += w * double(s.pack.scanned);
        f.copied += w * double(s.pack.copied);
        f.runs_encoded += w * double(s.pack.runs_encoded);
        f.composited += w * double(s.absorb.composited);
        f.runs_decoded += w * double(s.absorb.runs_decoded);
        f.rows_updated += w * double(s.absorb.rows_updated);
        // the terms of sim::exchange_seconds: latencies, and the larger direction's bytes
        const sim::RoundTraffic& t = traffic[p][k];
        if (t.peers.empty()) continue;
        f.latencies += w * sim::exchange_latencies(t.payload_out, t.payload_in);
        f.bytes +=
            w * (std::max(t.header_out, t.header_in) + std::max(t.payload_out, t.payload_in));
      }
  }
  return f;
}
} // namespace

FitResult fit_calibration(const ReferenceTable& ref, const Scenario& sc,
                          const sim::PlatformSpec& platform, const FitOptions& o) {
  if (o.rows.empty()) throw std::invalid_argument("calibrate: --rows names no reference row");
  const sim::Calibration priors = sim::load_calibration(o.priors);
  SceneRenderer renderer(sc.scene, o.cache);
  const auto& names = sim::cost_parameter_names();
  LeastSquaresProblem costs_problem, net_problem;
  for (const std::string& name : names) {
    sim::CostModel copy = priors.costs;
    costs_problem.prior.push_back(sim::cost_parameter(copy, name));
    costs_problem.scale.push_back(std::max(1e-12, sim::cost_parameter(copy, name)));
  }
  costs_problem.lambda = 1e-4;
  net_problem.prior = {platform.latency_s, 1.0 / platform.bandwidth_Bps};
  net_problem.scale = net_problem.prior;
  net_problem.lambda = 1e-4;
  std::vector<std::pair<std::string, RowFeatures>> rows;
  for (const std::string& row : o.rows) {
    const auto it = ref.rows.find(row);
    if (it == ref.rows.end())
      throw std::invalid_argument(fmt::format("calibrate: {} has no row {}", ref.file, row));
    const RowFeatures f = features(sc, renderer, method_by_name(row), ref.n);
    rows.emplace_back(row, f);
    const ReferenceRow& target = it->second;
    // relative residuals: every cell counts the same, whatever its size
    const double cpy = target.cpy * 1e-3, cal = target.cal * 1e-3, com = target.com * 1e-3;
    costs_problem.A.push_back({f.scanned / cpy, f.copied / cpy, f.runs_encoded / cpy, 0, 0, 0});
    costs_problem.b.push_back(1.0);
    costs_problem.A.push_back(
        {0, 0, 0, f.composited / cal, f.runs_decoded / cal, f.rows_updated / cal});
    costs_problem.b.push_back(1.0);
    net_problem.A.push_back({f.latencies / com, f.bytes / com});
    net_problem.b.push_back(1.0);
  }
  FitResult out;
  const std::vector<double> x = solve_nonnegative(costs_problem);
  for (std::size_t j = 0; j < names.size(); ++j)
    sim::cost_parameter(out.costs, names[j]) = x[j];
  if (o.network) {
    std::vector<double> y = solve_nonnegative(net_problem);
    if (!(y[0] > 0)) {
      // The rows cannot separate latency from bandwidth (the fit wants latency <= 0): keep the
      // prior latency and fit the bandwidth alone, saying so.
      fmt::print(
          stderr,
          "calibrate --network: latency not identifiable from these rows; keeping the prior {} s\n",
          platform.latency_s);
      LeastSquaresProblem bw = net_problem;
      for (std::size_t i = 0; i < bw.A.size(); ++i) {
        bw.b[i] -= bw.A[i][0] * platform.latency_s;
        bw.A[i] = {bw.A[i][1]};
      }
      bw.prior = {net_problem.prior[1]};
      bw.scale = {net_problem.scale[1]};
      y = {platform.latency_s, solve_nonnegative(bw)[0]};
    }
    if (!(y[1] > 0))
      throw std::runtime_error("calibrate --network: the fit gave a non-positive bandwidth");
    out.network = sim::NetworkOverride{platform.name, y[0], 1.0 / y[1]};
  }
  for (const auto& [row, f] : rows) {
    const ReferenceRow& t = ref.rows.at(row);
    out.cells.push_back(
        {row, "cpy", t.cpy, 1e3 * (x[0] * f.scanned + x[1] * f.copied + x[2] * f.runs_encoded)});
    out.cells.push_back(
        {row, "cal", t.cal,
         1e3 * (x[3] * f.composited + x[4] * f.runs_decoded + x[5] * f.rows_updated)});
    if (out.network)
      out.cells.push_back(
          {row, "com", t.com,
           1e3 * (out.network->latency_s * f.latencies + f.bytes / out.network->bandwidth_Bps)});
  }
  return out;
}

void write_calibration(const std::string& path, const FitResult& fit, const FitOptions& o,
                       const std::string& command) {
  toml::table meta;
  meta.insert("command", command);
  toml::array rows;
  for (const std::string& r : o.rows)
    rows.push_back(r);
  meta.insert("rows", rows);
  meta.insert("priors", o.priors);
  meta.insert("code_version", std::string(code_version()));
  toml::table costs;
  for (const std::string& name : sim::cost_parameter_names()) {
    sim::CostModel copy = fit.costs;
    costs.insert(name, sim::cost_parameter(copy, name));
  }
  toml::table fitted;
  for (const auto& c : fit.cells)
    fitted.insert(c.row + "_" + c.part, toml::array{c.target_ms, c.fitted_ms});
  toml::table root;
  root.insert("calibration", meta);
  root.insert("costs", costs);
  if (fit.network) {
    toml::table net;
    net.insert("platform", fit.network->platform);
    net.insert("latency_s", fit.network->latency_s);
    net.insert("bandwidth_Bps", fit.network->bandwidth_Bps);
    root.insert("network_override", net);
  }
  root.insert("fit", fitted);
  std::ostringstream body;
  body << root;
  write_atomically(path, [&](std::ostream& os) {
    os << "# Per-operation compute costs on one Pentium III 1 GHz CPU, in seconds: FITTED, not "
          "measured.\n"
       << "# Written by: " << command << "\n"
       << "# Method: least squares (relative residuals, weak pull towards the priors in "
       << o.priors << ",\n"
       << "# costs >= 0) of the named reference rows' T_cpy and T_cal against the kernels' work "
          "counters\n"
       << "# (mean per processor over the scenario's views); with --network also T_com against a\n"
       << "# contention-free exchange model (latency per message, bytes / bandwidth).\n"
       << "# Only the rows listed in [calibration] were used; every other row is a held-out "
          "prediction.\n"
       << "# [fit] gives, per fitted cell, [paper ms, fitted ms]. Regenerate with the command "
          "above.\n\n"
       << body.str() << '\n';
  });
}

} // namespace sortlast::app
