#include "tools/calibrate/host_calibration.hpp"

#include "compositing/inprocess.hpp"
#include "compositing/method.hpp"
#include "compositing/schedule.hpp"
#include "tools/calibrate/least_squares.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <Eigen/Dense>
#include <sys/utsname.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace sortlast::app {

namespace {
// Every counter the cost model charges varies across these: raw copies, BR and MBR updates,
// RLE, and both byte codecs, on both splittings.
const std::vector<std::string> kMethods = {"BS",        "BSBRC",       "BSLC",      "BSLBR",
                                           "BSLBRC",    "BSLMBR",      "BSLMBRC",   "BSLBR-zlib",
                                           "BSLBR-LZ4", "BSLMBR-zlib", "BSLMBR-LZ4"};

// The regressors of one side, in the order of its parameter names.
const std::vector<std::string> kPackNames = {
    "scan_per_pixel",         "copy_per_pixel",        "run_encode",
    "zlib_compress_per_byte", "lz4_compress_per_byte", "pack_per_call_s"};
const std::vector<std::string> kAbsorbNames = {
    "over_per_pixel",          "run_decode",       "row_update", "zlib_decompress_per_byte",
    "lz4_decompress_per_byte", "absorb_per_call_s"};

struct Row {
  std::vector<double> x;
  double seconds = 0;
};

void add_pack(Row& r, const WorkCounters& c) {
  const double v[] = {double(c.scanned),         double(c.copied),         double(c.runs_encoded),
                      double(c.zlib_compressed), double(c.lz4_compressed), 1.0};
  for (std::size_t i = 0; i < r.x.size(); ++i)
    r.x[i] += v[i];
}
void add_absorb(Row& r, const WorkCounters& c) {
  const double v[] = {double(c.composited),       double(c.runs_decoded),
                      double(c.rows_updated),     double(c.zlib_decompressed),
                      double(c.lz4_decompressed), 1.0};
  for (std::size_t i = 0; i < r.x.size(); ++i)
    r.x[i] += v[i];
}

// Non-negative least squares on relative errors: each row is divided by its measured time, so
// a small case counts as much as a large one, and the columns by their norms (conditioning).
std::vector<double> fit(const std::vector<Row>& rows, const std::vector<std::string>& names) {
  const std::size_t unknowns = names.size();
  Eigen::MatrixXd A(Eigen::Index(rows.size()), Eigen::Index(unknowns));
  Eigen::VectorXd b(Eigen::Index(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double w = 1.0 / std::max(rows[i].seconds, 1e-9);
    for (std::size_t j = 0; j < unknowns; ++j)
      A(Eigen::Index(i), Eigen::Index(j)) = rows[i].x[j] * w;
    b(Eigen::Index(i)) = 1.0;
  }
  Eigen::VectorXd norms = A.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    if (norms(j) == 0)
      throw std::runtime_error(
          fmt::format("calibrate-host: no case exercises '{}' (the scene may be blank)",
                      names[std::size_t(j)]));
    A.col(j) /= norms(j);
  }
  const Eigen::VectorXd y = nnls(A, b);
  std::vector<double> x(unknowns);
  for (std::size_t j = 0; j < unknowns; ++j)
    x[j] = y(Eigen::Index(j)) / norms(Eigen::Index(j));
  return x;
}

double rms_relative(const std::vector<Row>& rows, const std::vector<double>& x) {
  double sum = 0;
  for (const Row& r : rows) {
    double p = 0;
    for (std::size_t j = 0; j < x.size(); ++j)
      p += r.x[j] * x[j];
    sum += std::pow(p / r.seconds - 1.0, 2);
  }
  return std::sqrt(sum / double(rows.size()));
}

std::string first_line_with(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) {
      const auto colon = line.find(':');
      std::string v = colon == std::string::npos ? line : line.substr(colon + 1);
      v.erase(0, v.find_first_not_of(" \t"));
      return v;
    }
  return {};
}
} // namespace

std::map<std::string, std::string> describe_this_host() {
  std::map<std::string, std::string> h;
  h["cpu"] = first_line_with("/proc/cpuinfo", "model name");
  h["logical_cpus"] = std::to_string(std::thread::hardware_concurrency());
  h["memory"] = first_line_with("/proc/meminfo", "MemTotal");
  if (utsname u{}; ::uname(&u) == 0)
    h["kernel"] = fmt::format("{} {} {}", u.sysname, u.release, u.machine);
#if defined(__clang__)
  h["compiler"] = fmt::format("clang {}", __clang_version__);
#elif defined(__GNUC__)
  h["compiler"] = fmt::format("gcc {}", __VERSION__);
#endif
#ifdef NDEBUG
  h["build"] = "optimised (NDEBUG)";
#else
  h["build"] = "debug (assertions on): costs of a debug build";
#endif
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h["date"] = date;
  return h;
}

sim::CostModel HostCalibration::median_costs() const {
  sim::CostModel m;
  const auto& names = sim::all_cost_parameter_names();
  for (const HostCostEstimate& e : costs)
    if (std::find(names.begin(), names.end(), e.name) != names.end())
      sim::cost_parameter(m, e.name) = e.median;
  return m;
}

HostCalibration calibrate_host(const HostCalibrationOptions& o) {
  if (o.repetitions < 1) throw std::invalid_argument("calibrate-host: --reps must be >= 1");
  const Scenario sc = load_scenario(o.scenario);
  CacheOptions cache;
  if (!o.cache_dir.empty()) cache.directory = o.cache_dir;
  SceneRenderer renderer(sc.scene, cache);
  HostCalibration out;
  out.host = describe_this_host();
  out.methods = kMethods;
  out.views = sc.scene.sweep.views;
  out.repetitions = o.repetitions;
  for (int n : o.n.empty() ? sc.run.n : o.n)
    if (n >= 2 && is_power_of_two(n)) out.n.push_back(n);
  if (out.n.empty())
    throw std::runtime_error(
        fmt::format("{}: run.n has no power of two >= 2 (binary swap's n)", o.scenario));
  // subimages rendered (or read from the cache) once, outside the timed kernels
  std::vector<RenderedView> views;
  for (int n : out.n)
    for (int v = 0; v < sc.scene.sweep.views; ++v)
      views.push_back(renderer.render(n, v));

  std::map<std::string, std::vector<double>> samples;
  std::vector<Row> last_pack, last_absorb;
  for (int rep = 0; rep < o.repetitions; ++rep) {
    std::vector<Row> pack_rows, absorb_rows;
    for (const RenderedView& view : views)
      for (const std::string& name : kMethods) {
        // screens resident, as sortlast-mpi's are (compositor.hpp: make_resident): a first
        // write to a page of a lazy screen faults, 9 us a page on a VM, which no counter
        // charges
        const InProcessResult r = run_in_process(method_by_name(name), view.subimages, view.order,
                                                 ScreenMemory::Resident);
        Row p{std::vector<double>(kPackNames.size(), 0.0), 0.0};
        Row a{std::vector<double>(kAbsorbNames.size(), 0.0), 0.0};
        for (const ProcessorTrace& t : r.processors)
          for (const StageRecord& s : t.stages) {
            add_pack(p, s.pack);
            add_absorb(a, s.absorb);
            p.seconds += s.pack_wall_s;
            a.seconds += s.absorb_wall_s;
          }
        pack_rows.push_back(std::move(p));
        absorb_rows.push_back(std::move(a));
      }
    const auto xp = fit(pack_rows, kPackNames);
    const auto xa = fit(absorb_rows, kAbsorbNames);
    for (std::size_t j = 0; j < xp.size(); ++j)
      samples[kPackNames[j]].push_back(xp[j]);
    for (std::size_t j = 0; j < xa.size(); ++j)
      samples[kAbsorbNames[j]].push_back(xa[j]);
    out.cases = int(pack_rows.size());
    last_pack = std::move(pack_rows);
    last_absorb = std::move(absorb_rows);
  }
  auto estimate = [&](const std::string& name) {
    std::vector<double> s = samples.at(name);
    std::sort(s.begin(), s.end());
    const std::size_t m = s.size() / 2;
    const double median = s.size() % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
    return HostCostEstimate{name, median, s.front(), s.back()};
  };
  for (const std::string& name : sim::all_cost_parameter_names())
    out.costs.push_back(estimate(name));
  out.costs.push_back(estimate("pack_per_call_s"));
  out.costs.push_back(estimate("absorb_per_call_s"));
  std::vector<double> xp, xa;
  for (const std::string& n : kPackNames)
    xp.push_back(estimate(n).median);
  for (const std::string& n : kAbsorbNames)
    xa.push_back(estimate(n).median);
  const double rp = rms_relative(last_pack, xp), ra = rms_relative(last_absorb, xa);
  out.rms_relative_residual = std::sqrt(0.5 * (rp * rp + ra * ra));
  return out;
}

void write_host_calibration(const std::string& path, const HostCalibration& c,
                            const std::string& command) {
  toml::table meta;
  meta.insert("command", command);
  meta.insert("rows", toml::array{}); // fitted to no reference row: measured
  meta.insert(
      "source",
      fmt::format(
          "MEASURED on this host by `sortlast calibrate-host` "
          "(tools/calibrate/host_calibration.hpp): "
          "{} methods x {} views x n = {} composited in process ({} cases a repetition), each "
          "processor's pack and absorb timed, per-case sums regressed by non-negative least "
          "squares "
          "on the work counters; {} repetitions, each a fit: [costs] holds the median, "
          "[repetitions] [median, min, max]. RMS relative residual of the median fit: {:.1f} %. "
          "The per-call terms (pack_per_call_s, absorb_per_call_s) are what no counter explains; "
          "the cost model does not charge them.",
          c.methods.size(), c.views, fmt::join(c.n, ", "), c.cases, c.repetitions,
          100 * c.rms_relative_residual));
  toml::table host;
  for (const auto& [k, v] : c.host)
    host.insert(k, v);
  toml::table reps, costs;
  for (const HostCostEstimate& e : c.costs) {
    reps.insert(e.name, toml::array{e.median, e.low, e.high});
    if (e.name != "pack_per_call_s" && e.name != "absorb_per_call_s")
      costs.insert(e.name, e.median);
  }
  toml::table root;
  root.insert("calibration", std::move(meta));
  root.insert("host", std::move(host));
  root.insert("repetitions", std::move(reps));
  root.insert("costs", std::move(costs));
  write_atomically(path, [&](std::ostream& os) {
    os << "# Per-operation compute costs of one host, in seconds, MEASURED (not fitted to any "
          "run):\n# [calibration].source says how; [host] what machine; regenerate with "
          "[calibration].command.\n\n"
       << root << "\n";
  });
}

} // namespace sortlast::app
