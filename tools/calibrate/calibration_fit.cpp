#include "tools/calibrate/calibration_fit.hpp"
#include "tools/store/code_version.hpp"

#include "compositing/synthetic.hpp" // SplitMix64
#include "sim/analytic/network_bound.hpp"
#include "tools/calibrate/least_squares.hpp"
#include "tools/run/scenario_run.hpp"
#include "tools/store/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <toml++/toml.h>
#include <tuple>

namespace sortlast::app {

namespace {
constexpr int kCostParameters = 6;
constexpr int kAllParameters = 8; // + latency_s, inv_bandwidth_s_per_B
constexpr const char* kCellParts[] = {"cpy", "cal", "com"};

// Per view, the mean per processor of what the cost model and the network see: the columns of
// the surrogate, in the parameters' order.
using Features = std::array<double, kAllParameters>;

Features view_features(const CaseTrace& trace) {
  Features f{};
  const auto& procs = trace.processors;
  const auto traffic = sim::round_traffic(procs);
  const double w = 1.0 / double(procs.size());
  for (std::size_t p = 0; p < procs.size(); ++p)
    for (std::size_t k = 0; k < procs[p].stages.size(); ++k) {
      const StageRecord& s = procs[p].stages[k];
      f[0] += w * double(s.pack.scanned);
      f[1] += w * double(s.pack.copied);
      f[2] += w * double(s.pack.runs_encoded);
      f[3] += w * double(s.absorb.composited);
      f[4] += w * double(s.absorb.runs_decoded);
      f[5] += w * double(s.absorb.rows_updated);
      // the terms of sim::exchange_seconds: latencies, and the larger direction's bytes
      const sim::RoundTraffic& t = traffic[p][k];
      if (t.peers.empty()) continue;
      f[6] += w * sim::exchange_latencies(t.payload_out, t.payload_in);
      f[7] += w * (std::max(t.header_out, t.header_in) + std::max(t.payload_out, t.payload_in));
    }
  return f;
}

// The parameters a cell's surrogate depends on: [first, last).
std::pair<int, int> cell_columns(int part) {
  return part == 0 ? std::pair{0, 3} : part == 1 ? std::pair{3, 6} : std::pair{6, 8};
}

double breakdown_part(const sim::Breakdown& b, int part) {
  return part == 0 ? b.cpy : part == 1 ? b.cal : b.com;
}

struct Cell {
  std::size_t row; // index into the engine's methods
  int part;        // 0 cpy, 1 cal, 2 com
  double target;   // seconds
};

// Everything one fit needs: the cells, each row's per-view features, the priors.
struct Problem {
  std::vector<Cell> cells;
  std::vector<std::vector<Features>> features; // [engine row][view]
  std::vector<double> prior;                   // kAllParameters (network ones unused without)
  std::vector<double> low, high;               // kAllParameters: the bounds of each
  int parameters = kCostParameters;
};

Features mean_features(const std::vector<Features>& views, const std::vector<int>& sample) {
  Features f{};
  for (int v : sample)
    for (int j = 0; j < kAllParameters; ++j)
      f[static_cast<std::size_t>(j)] +=
          views[static_cast<std::size_t>(v)][static_cast<std::size_t>(j)] / double(sample.size());
  return f;
}

double surrogate(const Features& f, int part, const std::vector<double>& theta) {
  const auto [a, b] = cell_columns(part);
  double s = 0;
  for (int j = a; j < b; ++j)
    s += f[static_cast<std::size_t>(j)] * theta[static_cast<std::size_t>(j)];
  return s;
}

// d relative residual / d log(parameter): rho * feature * value / target.
Eigen::MatrixXd jacobian(const Problem& p, const std::vector<Features>& rows,
                         const std::vector<double>& rho, const std::vector<double>& theta) {
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p.cells.size()), p.parameters);
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    const Cell& c = p.cells[i];
    const auto [a, b] = cell_columns(c.part);
    for (int j = a; j < b && j < p.parameters; ++j)
      J(static_cast<Eigen::Index>(i), j) = rho[i] * rows[c.row][static_cast<std::size_t>(j)] *
                                           theta[static_cast<std::size_t>(j)] / c.target;
  }
  return J;
}

// Bounded least squares of the relative residuals over the fitted parameters (each within its
// bounds), the others held at theta's values.
std::vector<double> solve(const Problem& p, const std::vector<Features>& rows,
                          const std::vector<double>& rho, const std::vector<int>& fitted,
                          std::vector<double> theta) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p.cells.size()),
                                            static_cast<Eigen::Index>(fitted.size()));
  Eigen::VectorXd b = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(p.cells.size()));
  for (std::size_t i = 0; i < p.cells.size(); ++i) {
    const Cell& c = p.cells[i];
    const auto [lo, hi] = cell_columns(c.part);
    for (int j = lo; j < hi; ++j) {
      const double a = rho[i] * rows[c.row][static_cast<std::size_t>(j)] / c.target;
      const auto k = std::find(fitted.begin(), fitted.end(), j);
      if (k != fitted.end()) // scaled by the prior: the unknowns are of order 1
        A(static_cast<Eigen::Index>(i), k - fitted.begin()) =
            a * p.prior[static_cast<std::size_t>(j)];
      else
        b(static_cast<Eigen::Index>(i)) -= a * theta[static_cast<std::size_t>(j)];
    }
  }
  Eigen::VectorXd lo(static_cast<Eigen::Index>(fitted.size()));
  Eigen::VectorXd hi(lo.size());
  for (std::size_t k = 0; k < fitted.size(); ++k) {
    const auto j = static_cast<std::size_t>(fitted[k]);
    lo(static_cast<Eigen::Index>(k)) = p.low[j] / p.prior[j];
    hi(static_cast<Eigen::Index>(k)) = p.high[j] / p.prior[j];
  }
  const Eigen::VectorXd x = bvls(A, b, lo, hi);
  for (std::size_t k = 0; k < fitted.size(); ++k)
    theta[static_cast<std::size_t>(fitted[k])] =
        x(static_cast<Eigen::Index>(k)) * p.prior[static_cast<std::size_t>(fitted[k])];
  return theta;
}

MachineSpec machine_for(const MachineSpec& base, const std::vector<double>& theta, bool network) {
  MachineSpec m = base;
  const auto& names = sim::cost_parameter_names();
  for (int j = 0; j < kCostParameters; ++j)
    sim::cost_parameter(m.calibration.costs, names[static_cast<std::size_t>(j)]) =
        theta[static_cast<std::size_t>(j)];
  if (network) {
    m.platform.latency_s = theta[6];
    m.platform.bandwidth_Bps = 1.0 / theta[7];
  }
  return m;
}

std::vector<int> all_views(int views) {
  std::vector<int> v(static_cast<std::size_t>(views));
  std::iota(v.begin(), v.end(), 0);
  return v;
}

// One fit through the engine: bounded surrogate least squares, engine replay, per-cell correction,
// until the surrogate equals the engine on every cell to the tolerance.
struct Solution {
  std::vector<Features> rows; // the problem's rows' features, averaged over every view
  std::vector<double> theta, rho;
  std::vector<int> fitted;
  int iterations = 0;
  double discrepancy = 0;
  std::vector<std::vector<sim::Breakdown>> engine; // [engine row][view], rows of `evaluated`
};

Solution fit_through_engine(const Problem& p, const EngineCells& engine, const MachineSpec& base,
                            const FitOptions& o, const std::vector<std::string>& names,
                            const std::vector<std::size_t>& evaluated) {
  Solution s;
  for (const auto& per_view : p.features)
    s.rows.push_back(mean_features(per_view, all_views(engine.views())));
  const std::vector<Features>& rows = s.rows;
  s.theta = p.prior;
  s.rho.assign(p.cells.size(), 1.0);
  // identifiability at the priors
  const Eigen::MatrixXd J = jacobian(p, rows, s.rho, p.prior);
  if (o.fit.empty()) {
    s.fitted = identifiable_subset(J, o.max_condition);
    if (s.fitted.empty())
      throw std::invalid_argument("calibrate: the rows determine no parameter (all-zero Jacobian)");
  } else {
    for (const std::string& name : o.fit) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw std::invalid_argument(fmt::format("calibrate --fit {}: not a parameter (one of {})",
                                                name, fmt::join(names, ", ")));
      s.fitted.push_back(static_cast<int>(it - names.begin()));
    }
    std::sort(s.fitted.begin(), s.fitted.end());
    Eigen::MatrixXd sub(J.rows(), static_cast<Eigen::Index>(s.fitted.size()));
    std::vector<std::string> sub_names;
    for (std::size_t k = 0; k < s.fitted.size(); ++k) {
      sub.col(static_cast<Eigen::Index>(k)) = J.col(s.fitted[k]);
      sub_names.push_back(names[static_cast<std::size_t>(s.fitted[k])]);
    }
    require_identifiable(sub, sub_names, o.max_condition);
  }
  for (s.iterations = 1; s.iterations <= o.max_iterations; ++s.iterations) {
    s.theta = solve(p, rows, s.rho, s.fitted, p.prior);
    s.engine = engine.evaluate(machine_for(base, s.theta, o.network), evaluated);
    s.discrepancy = 0;
    std::vector<double> next = s.rho;
    for (std::size_t i = 0; i < p.cells.size(); ++i) {
      const Cell& c = p.cells[i];
      const double e = breakdown_part(mean_breakdown(s.engine[c.row]), c.part);
      const double sur = surrogate(rows[c.row], c.part, s.theta);
      // relative, except for cells the solution makes vanish (a cost fitted to 0): below a
      // picosecond, far under any clock's resolution, the difference is absolute
      s.discrepancy =
          std::max(s.discrepancy, std::fabs(s.rho[i] * sur - e) / std::max(std::fabs(e), 1e-12));
      if (sur > 0) next[i] = e / sur;
    }
    if (s.discrepancy <= o.engine_tolerance) return s;
    s.rho = next;
  }
  throw std::runtime_error(fmt::format(
      "calibrate: the surrogate did not reach the engine within {} % after {} iterations "
      "(last difference {:.2f} %)",
      100 * o.engine_tolerance, o.max_iterations, 100 * s.discrepancy));
}

double t_all(const std::vector<sim::Breakdown>& views) {
  return mean_breakdown(views).all();
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * double(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - double(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

Problem make_problem(const ReferenceTable& ref, const EngineCells& engine,
                     const std::vector<std::string>& rows, const std::vector<double>& prior,
                     const std::vector<double>& low, const std::vector<double>& high,
                     bool network) {
  Problem p;
  p.prior = prior;
  p.low = low;
  p.high = high;
  p.parameters = network ? kAllParameters : kCostParameters;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const ReferenceRow& target = ref.rows.at(rows[r]);
    for (int part = 0; part < (network ? 3 : 2); ++part)
      p.cells.push_back({r, part, 1e-3 * target.part(kCellParts[part])});
    const auto m = static_cast<std::size_t>(
        std::find(engine.methods().begin(), engine.methods().end(), rows[r]) -
        engine.methods().begin());
    std::vector<Features> views;
    views.reserve(static_cast<std::size_t>(engine.views()));
    for (int v = 0; v < engine.views(); ++v)
      views.push_back(view_features(engine.trace(m, v)));
    p.features.push_back(views);
  }
  for (const Cell& c : p.cells)
    if (!(c.target > 0))
      throw std::invalid_argument(fmt::format("calibrate: {} has no positive T_{} to fit",
                                              rows[c.row], kCellParts[c.part]));
  return p;
}

// The engine's indices of the named rows (the problem's rows come first in every evaluation, so
// that cell.row indexes the engine's answer too).
std::vector<std::size_t> engine_rows(const EngineCells& engine,
                                     const std::vector<std::string>& rows) {
  std::vector<std::size_t> out;
  out.reserve(rows.size());
  for (const std::string& r : rows)
    out.push_back(static_cast<std::size_t>(
        std::find(engine.methods().begin(), engine.methods().end(), r) - engine.methods().begin()));
  return out;
}
} // namespace

std::vector<std::string> fit_parameter_names(bool network) {
  std::vector<std::string> names = sim::cost_parameter_names();
  if (network) {
    names.emplace_back("latency_s");
    names.emplace_back("inv_bandwidth_s_per_B");
  }
  return names;
}

namespace {
// The work traces of every reference row, recorded first if the cache lacks any.
std::unique_ptr<EngineCells> reference_traces(const ReferenceTable& ref, const Scenario& sc,
                                              const FitOptions& o) {
  auto load_traces = [&] { return std::make_unique<EngineCells>(sc, ref.order, ref.n, o.cache); };
  try {
    return load_traces();
  } catch (const MissingTrace&) {
    RunOptions run;
    run.cache = o.cache;
    run.quiet = true;
    run.jobs = o.jobs;
    run.methods = ref.order;
    run.overrides.costs = o.priors; // traces are work, not time: any costs record them
    Scenario at_n = sc;
    at_n.run.n = {ref.n};
    run_scenario(at_n, run);
    return load_traces();
  }
}

// Every parameter's prior: the priors file's costs, the platform's latency and 1 / bandwidth.
std::vector<double> prior_values(const sim::Calibration& priors, const sim::PlatformSpec& platform,
                                 const std::vector<std::string>& names, const FitOptions& o) {
  std::vector<double> prior(kAllParameters, 0.0);
  for (int j = 0; j < kCostParameters; ++j) {
    sim::CostModel c = priors.costs;
    prior[static_cast<std::size_t>(j)] = sim::cost_parameter(c, names[static_cast<std::size_t>(j)]);
  }
  prior[6] = platform.latency_s;
  prior[7] = 1.0 / platform.bandwidth_Bps;
  for (int j = 0; j < (o.network ? kAllParameters : kCostParameters); ++j)
    if (!(prior[static_cast<std::size_t>(j)] > 0))
      throw std::invalid_argument(fmt::format("calibrate: the prior of {} in {} must be > 0",
                                              names[static_cast<std::size_t>(j)], o.priors));
  return prior;
}

// The bounds: the priors' [bounds] for the costs, the platform's ranges for the network; each
// must hold its prior.
struct Bounds {
  std::vector<double> low, high;
};
Bounds parameter_bounds(const sim::Calibration& priors, const sim::PlatformSpec& platform,
                        const std::vector<std::string>& names, const std::vector<double>& prior,
                        const FitOptions& o) {
  const double inf = std::numeric_limits<double>::infinity();
  Bounds b{std::vector<double>(kAllParameters, 0.0), std::vector<double>(kAllParameters, inf)};
  std::vector<double>&low = b.low, &high = b.high;
  for (int j = 0; j < kCostParameters; ++j) {
    const auto it = priors.bounds.find(names[static_cast<std::size_t>(j)]);
    if (it == priors.bounds.end()) continue;
    low[static_cast<std::size_t>(j)] = it->second.first;
    high[static_cast<std::size_t>(j)] = it->second.second;
  }
  if (platform.latency_range_s) std::tie(low[6], high[6]) = *platform.latency_range_s;
  if (platform.bandwidth_range_Bps) {
    low[7] = 1.0 / platform.bandwidth_range_Bps->second;
    high[7] = 1.0 / platform.bandwidth_range_Bps->first;
  }
  for (int j = 0; j < (o.network ? kAllParameters : kCostParameters); ++j) {
    const auto ju = static_cast<std::size_t>(j);
    // relative slack: 1 / (1 / bw) need not round back to bw
    if (prior[ju] < low[ju] * (1 - 1e-12) || prior[ju] > high[ju] * (1 + 1e-12))
      throw std::invalid_argument(fmt::format(
          "calibrate: the prior of {} ({:g}) lies outside its bounds [{:g}, {:g}] ({})", names[ju],
          prior[ju], low[ju], high[ju], j < kCostParameters ? o.priors : platform.file));
    low[ju] = std::min(low[ju], prior[ju]);
    high[ju] = std::max(high[ju], prior[ju]);
  }
  return b;
}

// What the cells determine: the Jacobian's rank and condition at the prior, of the fitted
// columns at the prior, and of the fitted columns at the solution.
void analyse_identifiability(const Problem& problem, const Solution& main,
                             const std::vector<double>& prior, FitResult& out) {
  const std::vector<Features>& rows = main.rows;
  std::vector<double> ones(problem.cells.size(), 1.0);
  auto columns = [&](const Eigen::MatrixXd& J) {
    Eigen::MatrixXd sub(J.rows(), static_cast<Eigen::Index>(main.fitted.size()));
    for (std::size_t k = 0; k < main.fitted.size(); ++k)
      sub.col(static_cast<Eigen::Index>(k)) = J.col(main.fitted[k]);
    return sub;
  };
  const Eigen::MatrixXd at_prior = jacobian(problem, rows, ones, prior);
  out.at_prior = analyse_jacobian(at_prior);
  out.fitted_at_prior = analyse_jacobian(columns(at_prior));
  out.fitted_set = analyse_jacobian(columns(jacobian(problem, rows, main.rho, main.theta)));
}

// Bootstrap over views: the parameters of each resample, and the held-out rows' T_all under
// them (ms, per held-out row).
struct Bootstrap {
  std::vector<std::vector<double>> thetas;
  std::vector<std::vector<double>> held_all;
};
Bootstrap bootstrap_views(const Problem& problem, const Solution& main, const EngineCells& engine,
                          const MachineSpec& base, const std::vector<std::string>& held,
                          const std::vector<double>& prior, const FitOptions& o) {
  Bootstrap out;
  out.held_all.resize(held.size());
  SplitMix64 rng(0x5eed);
  for (int b = 0; b < o.bootstrap; ++b) {
    std::vector<int> sample;
    sample.reserve(static_cast<std::size_t>(engine.views()));
    for (int v = 0; v < engine.views(); ++v)
      sample.push_back(static_cast<int>(rng.next() % static_cast<std::uint64_t>(engine.views())));
    std::vector<Features> rows;
    for (const auto& per_view : problem.features)
      rows.push_back(mean_features(per_view, sample));
    const std::vector<double> theta = solve(problem, rows, main.rho, main.fitted, prior);
    out.thetas.push_back(theta);
    if (!held.empty()) {
      const auto e =
          engine.evaluate(machine_for(base, theta, o.network), engine_rows(engine, held));
      for (std::size_t h = 0; h < held.size(); ++h)
        out.held_all[h].push_back(1e3 * t_all(e[h]));
    }
  }
  return out;
}

// One fitted (or fixed) parameter as the results report it: prior, value, bounds, whether it
// ended on one, and its bootstrap spread.
FitResult::Parameter parameter_result(int j, const std::vector<std::string>& names,
                                      const std::vector<double>& prior, const Bounds& bounds,
                                      const Solution& main,
                                      const std::vector<std::vector<double>>& thetas) {
  const auto ju = static_cast<std::size_t>(j);
  FitResult::Parameter par;
  par.name = names[ju];
  par.prior = prior[ju];
  par.value = main.theta[ju];
  par.fitted = std::find(main.fitted.begin(), main.fitted.end(), j) != main.fitted.end();
  par.low = bounds.low[ju];
  par.high = bounds.high[ju];
  // bvls leaves an unknown on a bound exactly at it (x = bound / prior, theta = x * prior); an
  // infinite bound (none given) is never reached
  const auto near = [](double a, double b) {
    return std::isfinite(b) && std::fabs(a - b) <= 1e-12 * std::fabs(b);
  };
  if (par.fitted && par.low < par.high) {
    if (near(par.value, par.low)) par.at_bound = "low";
    if (near(par.value, par.high)) par.at_bound = "high";
  }
  if (par.fitted && thetas.size() > 1) {
    double m = 0, var = 0;
    for (const auto& t : thetas)
      m += t[ju] / double(thetas.size());
    for (const auto& t : thetas)
      var += (t[ju] - m) * (t[ju] - m);
    par.spread = std::sqrt(var / double(thetas.size() - 1));
  }
  return par;
}

// Leave one row out: fit on every other reference row, predict the one left out.
std::vector<FitResult::Prediction>
leave_one_out(const ReferenceTable& ref, const EngineCells& engine, const MachineSpec& base,
              const std::vector<double>& prior, const Bounds& bounds,
              const std::vector<std::string>& names, const FitOptions& o) {
  std::vector<FitResult::Prediction> out;
  for (const std::string& left : ref.order) {
    std::vector<std::string> train;
    for (const std::string& r : ref.order)
      if (r != left) train.push_back(r);
    const Problem p = make_problem(ref, engine, train, prior, bounds.low, bounds.high, o.network);
    std::vector<std::string> evaluated = train;
    evaluated.push_back(left);
    FitOptions auto_set = o;
    auto_set.fit.clear(); // the identifiable set of these rows
    const Solution s =
        fit_through_engine(p, engine, base, auto_set, names, engine_rows(engine, evaluated));
    out.push_back({left, ref.rows.at(left).all, 1e3 * t_all(s.engine[train.size()]), 0, 0});
  }
  return out;
}
} // namespace

FitResult fit_calibration(const ReferenceTable& ref, const Scenario& sc,
                          const sim::PlatformSpec& platform, const FitOptions& o) {
  if (o.rows.empty()) throw std::invalid_argument("calibrate: --rows names no reference row");
  for (const std::string& row : o.rows)
    if (!ref.rows.count(row))
      throw std::invalid_argument(fmt::format("calibrate: {} has no row {}", ref.file, row));
  const sim::Calibration priors = sim::load_calibration(o.priors);
  const std::vector<std::string> names = fit_parameter_names(o.network);
  const std::unique_ptr<EngineCells> traces = reference_traces(ref, sc, o);
  const EngineCells& engine = *traces;
  MachineSpec base;
  base.platform = platform; // the platform file's network: the priors
  base.calibration = priors;
  base.calibration.network.reset();
  base.model = sim::check_network_model(sc.run.model);
  const std::vector<double> prior = prior_values(priors, platform, names, o);

  // held-out rows follow the fitted ones in the engine's evaluations
  std::vector<std::string> held;
  for (const std::string& r : ref.order)
    if (std::find(o.rows.begin(), o.rows.end(), r) == o.rows.end()) held.push_back(r);
  std::vector<std::string> evaluated_rows = o.rows;
  evaluated_rows.insert(evaluated_rows.end(), held.begin(), held.end());

  const Bounds bounds = parameter_bounds(priors, platform, names, prior, o);
  const Problem problem =
      make_problem(ref, engine, o.rows, prior, bounds.low, bounds.high, o.network);
  const Solution main =
      fit_through_engine(problem, engine, base, o, names, engine_rows(engine, evaluated_rows));

  FitResult out;
  out.bounds_source = priors.bounds_source;
  if (o.network && !platform.network_bounds_source.empty())
    out.bounds_source += (out.bounds_source.empty() ? "" : "\n") + platform.network_bounds_source;
  out.iterations = main.iterations;
  out.engine_discrepancy = main.discrepancy;
  analyse_identifiability(problem, main, prior, out);
  const MachineSpec fitted = machine_for(base, main.theta, o.network);
  out.costs = fitted.calibration.costs;
  if (o.network)
    out.network = sim::NetworkOverride{platform.name, main.theta[6], 1.0 / main.theta[7]};
  for (std::size_t i = 0; i < problem.cells.size(); ++i) {
    const Cell& c = problem.cells[i];
    out.cells.push_back({o.rows[c.row], kCellParts[c.part], 1e3 * c.target,
                         1e3 * breakdown_part(mean_breakdown(main.engine[c.row]), c.part)});
  }

  const Bootstrap boot = bootstrap_views(problem, main, engine, base, held, prior, o);
  out.bootstrap = o.bootstrap;
  for (int j = 0; j < static_cast<int>(names.size()); ++j)
    out.parameters.push_back(parameter_result(j, names, prior, bounds, main, boot.thetas));
  for (std::size_t h = 0; h < held.size(); ++h) {
    FitResult::Prediction pr;
    pr.row = held[h];
    pr.paper_ms = ref.rows.at(held[h]).all;
    pr.predicted_ms = 1e3 * t_all(main.engine[o.rows.size() + h]);
    if (!boot.held_all[h].empty()) {
      pr.low_ms = quantile(boot.held_all[h], 0.05);
      pr.high_ms = quantile(boot.held_all[h], 0.95);
    }
    out.held_out.push_back(pr);
  }
  if (o.cross_validation && ref.order.size() > 1)
    out.leave_one_out = leave_one_out(ref, engine, base, prior, bounds, names, o);
  return out;
}

std::vector<std::string> at_bound_lines(const FitResult& fit) {
  std::vector<std::string> lines;
  for (const auto& p : fit.parameters) {
    if (p.at_bound.empty()) continue;
    if (p.name == "inv_bandwidth_s_per_B") // stated as the bandwidth: its bounds swap
      lines.push_back(fmt::format(
          "bandwidth_Bps = {:.4g} B/s on its {} bound (bounds [{:.4g}, {:.4g}], prior {:.4g})",
          1 / p.value, p.at_bound == "low" ? "high" : "low", 1 / p.high, 1 / p.low, 1 / p.prior));
    else
      lines.push_back(
          fmt::format("{} = {:.4g} s on its {} bound (bounds [{:.4g}, {:.4g}], prior {:.4g})",
                      p.name, p.value, p.at_bound, p.low, p.high, p.prior));
  }
  return lines;
}

namespace {
// [calibration]: how the file was made (command, rows, priors, code version), which parameters
// were fitted, which ended on a bound, and where the bounds and codec costs come from.
toml::table calibration_meta(const FitResult& fit, const FitOptions& o,
                             const std::string& command) {
  toml::table meta;
  meta.insert("command", command);
  toml::array rows;
  for (const std::string& r : o.rows)
    rows.push_back(r);
  meta.insert("rows", rows);
  meta.insert("priors", o.priors);
  if (!o.compute_host.empty()) meta.insert("compute_host", o.compute_host);
  if (!o.platform.empty()) meta.insert("platform", o.platform);
  meta.insert("code_version", std::string(code_version()));
  toml::array fitted, fixed;
  for (const auto& p : fit.parameters)
    (p.fitted ? fitted : fixed).push_back(p.name);
  meta.insert("fitted", fitted);
  meta.insert("fixed_at_prior", fixed);
  toml::array on_bound;
  for (const std::string& line : at_bound_lines(fit))
    on_bound.push_back(line);
  meta.insert("at_bound", on_bound); // empty: no fitted parameter ended on a bound
  if (!fit.bounds_source.empty()) meta.insert("bounds_source", fit.bounds_source);
  // the byte codecs' costs are the priors' (never fitted): so is their provenance
  const sim::Calibration priors = sim::load_calibration(o.priors);
  if (!priors.codec_costs_source.empty())
    meta.insert("codec_costs_source", priors.codec_costs_source);
  meta.insert("iterations", fit.iterations);
  meta.insert("engine_discrepancy", fit.engine_discrepancy);
  meta.insert("engine_tolerance", o.engine_tolerance);
  return meta;
}

// [identifiability]: the Jacobian's rank and conditions (fit_calibration).
toml::table identifiability_table(const FitResult& fit, const FitOptions& o) {
  toml::table ident;
  ident.insert("max_condition", o.max_condition);
  ident.insert("cells", static_cast<std::int64_t>(fit.cells.size()));
  ident.insert("parameters", static_cast<std::int64_t>(fit.parameters.size()));
  ident.insert("rank_at_prior", fit.at_prior.rank);
  ident.insert("condition_at_prior", fit.at_prior.condition); // inf: rank-deficient
  ident.insert("fitted_rank", fit.fitted_set.rank);
  ident.insert("fitted_condition_at_prior", fit.fitted_at_prior.condition);
  ident.insert("fitted_condition", fit.fitted_set.condition);
  return ident;
}

// The comment block at the top of a calibration file: what the values are and how they were
// obtained.
std::string calibration_header(const FitOptions& o, const std::string& command) {
  std::ostringstream os;
  os << "# Per-operation compute costs, in seconds: FITTED, not measured. Fitted to: "
     << o.target_description << "\n"
     << "# Written by: " << command << "\n"
     << "# Method (tools/calibrate/calibration_fit.hpp): bounded least squares (Stark-Parker "
        "BVLS) of the\n"
     << "# relative residuals of the rows' T_cpy, T_cal" << (o.network ? ", T_com" : "")
     << " against the work traces' counters, corrected\n"
     << "# cell by cell to the SimGrid engine's replay until both agree to engine_tolerance.\n"
     << "# Only [calibration].fitted were fitted (the parameters the cells determine, "
        "[identifiability]);\n"
     << "# fixed_at_prior keep their priors (costs from " << o.priors
     << ", latency and bandwidth from\n# the platform file's [network]).\n"
     << "# Each fitted parameter stays within [bounds] / [network_bounds] (their sources: "
        "[calibration].bounds_source);\n# [calibration].at_bound lists those that ended on "
        "one (the scene or the model is then wrong).\n"
     << "# The byte codecs' costs (zlib_*, lz4_*_per_byte) are not fitted either (no reference "
        "row\n# uses them): copied from the priors, with [calibration].codec_costs_source.\n"
     << "# [fit]: per fitted cell [paper ms, engine ms]. [uncertainty]: per fitted parameter "
        "[prior,\n"
     << "# value, bootstrap standard deviation over views: surrogate refits of resampled views "
        "with the\n# engine corrections frozen; the paper's cells stay fixed]. [held_out]: per "
        "row not fitted [paper T_all,\n"
     << "# predicted T_all, bootstrap 5 %, 95 %] in ms. [leave_one_out]: per reference row "
        "[paper T_all,\n"
     << "# T_all predicted by a fit through the engine on every other row, of the parameters "
        "those rows\n# determine] in ms. Regenerate with the command above.\n\n";
  return os.str();
}
} // namespace

void write_calibration(const std::string& path, const FitResult& fit, const FitOptions& o,
                       const std::string& command) {
  const toml::table meta = calibration_meta(fit, o, command);
  const toml::table ident = identifiability_table(fit, o);
  toml::table costs; // the fitted and fixed ones, and the byte codecs' (the priors', unfitted)
  for (const std::string& name : sim::all_cost_parameter_names()) {
    sim::CostModel copy = fit.costs;
    costs.insert(name, sim::cost_parameter(copy, name));
  }
  toml::table bounds; // the costs' (as the priors' [bounds] are written)
  toml::table network_bounds;
  for (const auto& p : fit.parameters) {
    if (!std::isfinite(p.high)) continue;
    if (p.name == "latency_s")
      network_bounds.insert("latency_range_s", toml::array{p.low, p.high});
    else if (p.name == "inv_bandwidth_s_per_B")
      network_bounds.insert("bandwidth_range_Bps", toml::array{1 / p.high, 1 / p.low});
    else
      bounds.insert(p.name, toml::array{p.low, p.high});
  }
  toml::table spread;
  for (const auto& p : fit.parameters)
    if (p.fitted) spread.insert(p.name, toml::array{p.prior, p.value, p.spread});
  toml::table cells;
  for (const auto& c : fit.cells)
    cells.insert(c.row + "_" + c.part, toml::array{c.target_ms, c.fitted_ms});
  toml::table held;
  for (const auto& h : fit.held_out)
    held.insert(h.row, toml::array{h.paper_ms, h.predicted_ms, h.low_ms, h.high_ms});
  toml::table loo;
  for (const auto& h : fit.leave_one_out)
    loo.insert(h.row, toml::array{h.paper_ms, h.predicted_ms});
  toml::table root;
  root.insert("calibration", meta);
  root.insert("identifiability", ident);
  root.insert("costs", costs);
  if (!bounds.empty()) root.insert("bounds", bounds);
  if (!network_bounds.empty()) root.insert("network_bounds", network_bounds);
  if (fit.network) {
    toml::table net;
    net.insert("platform", fit.network->platform);
    net.insert("latency_s", fit.network->latency_s);
    net.insert("bandwidth_Bps", fit.network->bandwidth_Bps);
    root.insert("network_override", net);
  }
  root.insert("fit", cells);
  if (!spread.empty()) root.insert("uncertainty", spread);
  if (!held.empty()) root.insert("held_out", held);
  if (!loo.empty()) root.insert("leave_one_out", loo);
  std::ostringstream body;
  body << root;
  write_atomically(
      path, [&](std::ostream& os) { os << calibration_header(o, command) << body.str() << '\n'; });
}

} // namespace sortlast::app
