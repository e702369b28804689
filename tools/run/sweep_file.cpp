#include "tools/run/sweep_file.hpp"

#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/toml_file.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace sortlast::app {

namespace {

constexpr std::size_t kMaxPoints = 1000000;

// A key of the scenario and where its value goes in the scenario file.
struct ScenarioKey {
  const char* key;
  const char* table; // "run" or "scene"
  const char* field;
  bool as_list; // n and method take one value in a sweep, a list in the scenario
};
constexpr ScenarioKey kScenarioKeys[] = {
    {"n", "run", "n", true},
    {"method", "run", "methods", true},
    {"views", "scene", "views", false},
    {"screen", "scene", "screen", false},
    {"model", "run", "model", false},
    {"platform", "run", "platform", false},
    {"processors_per_node", "run", "processors_per_node", false},
    {"noise", "run", "noise", false},
    {"seeds", "run", "seeds", false},
    {"crosstraffic", "run", "crosstraffic", false},
};
constexpr const char* kPlatformTables[] = {"network", "mpi", "noise", "platform", "topology"};

std::string known_keys() {
  std::string s = "scenario";
  for (const ScenarioKey& k : kScenarioKeys)
    s += std::string(", ") + k.key;
  for (const char* t : kPlatformTables)
    s += fmt::format(", \"{}.KEY\"", t);
  return s + ", \"costs.NAME\"";
}

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& key,
                       const std::string& what) {
  throw ScenarioError(sim::located(file, line, key, what));
}

nlohmann::json to_json(const toml::node& n) {
  if (n.is_integer()) return *n.value<std::int64_t>();
  if (n.is_floating_point()) return *n.value<double>();
  if (n.is_boolean()) return *n.value<bool>();
  if (n.is_string()) return *n.value<std::string>();
  if (const toml::array* a = n.as_array()) {
    nlohmann::json j = nlohmann::json::array();
    for (const toml::node& e : *a)
      j.push_back(to_json(e));
    return j;
  }
  return nullptr;
}

// A value as a TOML node, for patching the scenario or platform file.
void insert_value(toml::table& t, const std::string& key, const nlohmann::json& v, bool as_list) {
  auto node = [&](const nlohmann::json& x) -> toml::array {
    toml::array a;
    if (x.is_number_integer())
      a.push_back(x.get<std::int64_t>());
    else if (x.is_number())
      a.push_back(x.get<double>());
    else if (x.is_boolean())
      a.push_back(x.get<bool>());
    else if (x.is_string())
      a.push_back(x.get<std::string>());
    else if (x.is_array()) {
      toml::array inner;
      for (const auto& e : x)
        if (e.is_number_integer())
          inner.push_back(e.get<std::int64_t>());
        else if (e.is_number())
          inner.push_back(e.get<double>());
        else if (e.is_string())
          inner.push_back(e.get<std::string>());
        else
          inner.push_back(e.dump());
      a.push_back(std::move(inner));
    }
    return a;
  };
  toml::array one = node(v);
  if (as_list && v.is_array()) // n = [[8, 16], [32]]: a point's own list (the first runs 8 and 16)
    t.insert_or_assign(key, std::move(*one.get(0)->as_array()));
  else if (as_list)
    t.insert_or_assign(key, std::move(one));
  else if (!one.empty())
    t.insert_or_assign(key, *one.get(0));
}

// "a,b" -> {"a", "b"}: tied keys take one value together
std::vector<std::string> split_keys(const std::string& key) {
  std::vector<std::string> out;
  for (std::size_t start = 0; start <= key.size();) {
    const std::size_t comma = std::min(key.find(',', start), key.size());
    out.push_back(key.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

struct Axis {
  std::string key;
  std::size_t line;
  std::vector<nlohmann::json> values;
};

Axis read_axis(const std::string& file, const std::string& key, const toml::node& n) {
  Axis a{key, n.source().begin.line, {}};
  const std::string where = "grid.\"" + key + "\"";
  if (const toml::array* arr = n.as_array()) {
    if (arr->empty()) fail(file, a.line, where, "empty list (give at least one value)");
    for (const toml::node& e : *arr)
      a.values.push_back(to_json(e));
  } else if (const toml::table* t = n.as_table()) {
    // a range: { from, to, points, scale = "log" | "linear" }
    for (auto&& [k, v] : *t)
      if (k != "from" && k != "to" && k != "points" && k != "scale")
        fail(file, v.source().begin.line, where + "." + std::string(k.str()),
             "unknown key (a range has from, to, points, scale)");
    const auto from = (*t)["from"].value<double>();
    const auto to = (*t)["to"].value<double>();
    // integers only: toml++ converts a float to int64 unchecked (UB out of range)
    const auto points =
        (*t)["points"].is_integer() ? (*t)["points"].value<std::int64_t>() : std::nullopt;
    const std::string scale = (*t)["scale"].value_or(std::string("linear"));
    if (!from || !to || !points || !std::isfinite(*from) || !std::isfinite(*to))
      fail(file, a.line, where, "a range needs numbers from, to and an integer points");
    if (*points < 1 || *points > static_cast<std::int64_t>(kMaxPoints))
      fail(file, a.line, where, fmt::format("points = {}: expected 1 .. {}", *points, kMaxPoints));
    if (scale != "log" && scale != "linear")
      fail(file, a.line, where,
           fmt::format("scale = \"{}\": expected \"log\" or \"linear\"", scale));
    if (scale == "log" && !(*from > 0 && *to > 0))
      fail(file, a.line, where, "a log range needs from > 0 and to > 0");
    for (std::int64_t i = 0; i < *points; ++i) {
      const double f = *points == 1 ? 0.0 : double(i) / double(*points - 1);
      const double v =
          i == *points - 1 ? *to
          : scale == "log"
              ? std::pow(10.0, std::log10(*from) + f * (std::log10(*to) - std::log10(*from)))
              : *from + (*to - *from) * f;
      // 12 significant digits: 1e8, not 99999999.99999999, in the records and the platform
      a.values.emplace_back(std::stod(fmt::format("{:.12g}", v)));
    }
  } else {
    a.values.push_back(to_json(n)); // one value
  }
  return a;
}

// Checks a key's name (not its value) and returns where a problem with it is reported.
void check_key(const std::string& file, std::size_t line, const std::string& where,
               const std::string& key) {
  if (key == "scenario") return; // the base scenario file itself (relative to the sweep file)
  for (const ScenarioKey& k : kScenarioKeys)
    if (key == k.key) return;
  const auto dot = key.find('.');
  if (dot != std::string::npos && dot + 1 < key.size()) {
    const std::string table = key.substr(0, dot);
    const std::string name = key.substr(dot + 1);
    for (const char* t : kPlatformTables)
      if (table == t) return;
    if (table == "costs") {
      const auto& names = sim::all_cost_parameter_names();
      if (std::find(names.begin(), names.end(), name) != names.end()) return;
      std::string list;
      for (const std::string& n : names)
        list += (list.empty() ? "" : ", ") + n;
      fail(file, line, where, fmt::format("unknown cost constant (expected one of {})", list));
    }
  }
  fail(file, line, where, fmt::format("unknown key (expected one of {})", known_keys()));
}

std::string strip_location(const std::string& message) {
  static const std::regex located("^[^: ]+:[0-9]+: ");
  return std::regex_replace(message, located, "", std::regex_constants::format_first_only);
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct RawPoint {
  std::vector<std::pair<std::string, nlohmann::json>> values;
  std::vector<std::size_t> lines; // per value: where it was written
  std::string where_prefix;       // "grid" or "point[k]"
};

// [sweep]: the base scenario (checked to exist) and how the axes combine.
struct SweepHead {
  const toml::table* table = nullptr;
  std::string combine; // "product" | "zip"
};
SweepHead read_head(const toml::table& root, const std::string& path, SweepFile& sw) {
  for (auto&& [k, v] : root)
    if (k != "sweep" && k != "grid" && k != "point")
      fail(path, v.source().begin.line, std::string(k.str()),
           "unknown key (a sweep file has [sweep], [grid] and [[point]])");
  SweepHead h;
  h.table = root["sweep"].as_table();
  if (!h.table) fail(path, 1, "sweep", "missing table [sweep] (with scenario = \"FILE\")");
  const toml::table& head = *h.table;
  for (auto&& [k, v] : head)
    if (k != "scenario" && k != "combine")
      fail(path, v.source().begin.line, "sweep." + std::string(k.str()),
           "unknown key (expected scenario, combine)");
  const auto scenario = head["scenario"].value<std::string>();
  const auto dir = std::filesystem::path(path).parent_path();
  if (scenario) sw.scenario_path = (dir / *scenario).lexically_normal().string();
  // named here, at its line, rather than through the first point that reads it
  if (scenario && !std::filesystem::is_regular_file(sw.scenario_path))
    fail(path, head["scenario"].node()->source().begin.line, "sweep.scenario",
         fmt::format("{}: {}", sw.scenario_path,
                     std::filesystem::exists(sw.scenario_path) ? "is not a scenario file"
                                                               : "no such scenario file"));
  h.combine = head["combine"].value_or(std::string("product"));
  if (h.combine != "product" && h.combine != "zip")
    fail(path, head["combine"].node()->source().begin.line, "sweep.combine",
         fmt::format("\"{}\": expected \"product\" or \"zip\"", h.combine));
  return h;
}

// The grid's axes in the order written (TOML tables iterate sorted: ordered by line).
std::vector<Axis> read_axes(const toml::table& grid, const std::string& path) {
  std::vector<Axis> axes;
  for (auto&& [k, v] : grid) {
    const std::string key(k.str());
    // "a,b": tied keys, every point gives them the same value (e.g. link and backbone rate)
    for (const std::string& one : split_keys(key))
      check_key(path, v.source().begin.line, "grid.\"" + key + "\"", one);
    axes.push_back(read_axis(path, key, v));
  }
  std::stable_sort(axes.begin(), axes.end(),
                   [](const Axis& a, const Axis& b) { return a.line < b.line; });
  return axes;
}

// The number of grid points: the product of the axes' sizes, or their common size for "zip".
std::size_t grid_size(const std::vector<Axis>& axes, const std::string& combine,
                      const std::string& path) {
  std::size_t count = combine == "zip" ? axes.front().values.size() : 1;
  for (const Axis& a : axes) {
    if (combine == "zip" && a.values.size() != count)
      fail(path, a.line, "grid.\"" + a.key + "\"",
           fmt::format("{} values, but \"{}\" has {} (combine = \"zip\" takes the i-th "
                       "values together)",
                       a.values.size(), axes.front().key, count));
    if (combine == "product") {
      if (count > kMaxPoints / a.values.size())
        fail(path, a.line, "grid.\"" + a.key + "\"",
             fmt::format("the grid has more than {} points", kMaxPoints));
      count *= a.values.size();
    }
  }
  return count;
}

// A key given twice (alone and tied, say) would double the points.
void reject_key_varied_twice(const std::vector<Axis>& axes, const std::string& path) {
  std::vector<std::string> seen;
  for (const Axis& a : axes)
    for (const std::string& one : split_keys(a.key)) {
      if (std::find(seen.begin(), seen.end(), one) != seen.end())
        fail(path, a.line, "grid.\"" + a.key + "\"", fmt::format("\"{}\" is varied twice", one));
      seen.push_back(one);
    }
}

// [grid]: every combination of the axes' values (the last axis varies fastest), or the i-th
// values together for "zip".
std::vector<RawPoint> grid_points(const toml::node& g, const std::string& path,
                                  const std::string& combine) {
  const toml::table* grid = g.as_table();
  if (!grid) fail(path, g.source().begin.line, "grid", "expected a table of keys to vary");
  const std::vector<Axis> axes = read_axes(*grid, path);
  std::vector<RawPoint> raw;
  if (axes.empty()) return raw;
  const std::size_t count = grid_size(axes, combine, path);
  for (std::size_t i = 0; i < count; ++i) {
    RawPoint p;
    p.where_prefix = "grid";
    std::size_t rest = i;
    std::vector<std::size_t> pick(axes.size());
    for (std::size_t k = axes.size(); k-- > 0;) { // the last axis varies fastest
      const std::size_t size = combine == "zip" ? 1 : axes[k].values.size();
      pick[k] = combine == "zip" ? i : rest % size;
      rest /= size;
    }
    if (i == 0) reject_key_varied_twice(axes, path);
    for (std::size_t k = 0; k < axes.size(); ++k)
      for (const std::string& one : split_keys(axes[k].key)) {
        p.values.emplace_back(one, axes[k].values[pick[k]]);
        p.lines.push_back(axes[k].line);
      }
    raw.push_back(std::move(p));
  }
  return raw;
}

// [[point]]: explicit points, one value per key, in the order written.
std::vector<RawPoint> explicit_points(const toml::node& pts, const std::string& path) {
  const toml::array* arr = pts.as_array();
  if (!arr || !arr->is_array_of_tables())
    fail(path, pts.source().begin.line, "point", "expected [[point]] tables");
  std::vector<RawPoint> raw;
  std::size_t k = 0;
  for (const toml::node& e : *arr) {
    RawPoint p;
    p.where_prefix = fmt::format("point[{}]", k++);
    std::vector<std::pair<std::size_t, std::string>> order;
    for (auto&& [key, v] : *e.as_table()) {
      const std::string name(key.str());
      check_key(path, v.source().begin.line, p.where_prefix + ".\"" + name + "\"", name);
      if (v.is_table() || (v.is_array() && name != "screen"))
        fail(path, v.source().begin.line, p.where_prefix + ".\"" + name + "\"",
             "expected one value (lists belong in [grid])");
      order.emplace_back(v.source().begin.line, name);
    }
    if (order.empty())
      fail(path, e.source().begin.line, p.where_prefix, "an empty point (give it a key)");
    std::sort(order.begin(), order.end());
    for (const auto& [line, name] : order) {
      p.values.emplace_back(name, to_json(*e.as_table()->get(name)));
      p.lines.push_back(line);
    }
    raw.push_back(std::move(p));
  }
  return raw;
}

// A point's values sorted by where they go: the base scenario file, scenario tables, platform
// tables and cost constants.
struct PointPatches {
  std::string base; // the base scenario file
  toml::table scenario_patch, platform_patch;
  nlohmann::json scenario_values = nlohmann::json::object();
};
PointPatches sort_values(const RawPoint& p, SweepPoint& pt, const std::string& path,
                         const SweepFile& sw) {
  const auto dir = std::filesystem::path(path).parent_path();
  PointPatches out;
  out.base = sw.scenario_path;
  for (std::size_t vi = 0; vi < p.values.size(); ++vi) {
    const std::string& key = p.values[vi].first;
    const nlohmann::json& value = p.values[vi].second;
    pt.values[key] = value;
    if (key == "scenario") {
      if (!value.is_string())
        fail(path, p.lines[vi], p.where_prefix + ".\"scenario\"",
             "expected a scenario file name (relative to the sweep file)");
      out.base = (dir / value.get<std::string>()).lexically_normal().string();
      continue;
    }
    if (key == "model" && value == "dag") { // not a SimGrid model: the scenario's stays
      pt.dag = true;
      continue;
    }
    bool done = false;
    for (const ScenarioKey& k : kScenarioKeys)
      if (key == k.key) {
        nlohmann::json v = value;
        if (key == "platform" && v.is_string() &&
            v.get<std::string>().find('/') != std::string::npos)
          v = std::filesystem::absolute(dir / v.get<std::string>()).lexically_normal().string();
        if (!out.scenario_patch.contains(k.table))
          out.scenario_patch.insert(k.table, toml::table{});
        insert_value(*out.scenario_patch[k.table].as_table(), k.field, v, k.as_list);
        out.scenario_values[key] = v;
        done = true;
      }
    if (done) continue;
    const std::string table = key.substr(0, key.find('.'));
    const std::string name = key.substr(key.find('.') + 1);
    if (table == "costs") {
      if (!value.is_number() || !(value.get<double>() >= 0) || !std::isfinite(value.get<double>()))
        fail(path, p.lines[vi], p.where_prefix + ".\"" + key + "\"", "expected seconds >= 0");
      pt.overrides.cost_values.emplace_back(name, value.get<double>());
      continue;
    }
    if (!out.platform_patch.contains(table)) out.platform_patch.insert(table, toml::table{});
    insert_value(*out.platform_patch[table].as_table(), name, value, false);
  }
  return out;
}

// Fails naming the point's key that a message from the scenario or platform reader is about
// (the one whose target the message names; else the point's first key).
[[noreturn]] void point_failed(const RawPoint& p, const SweepPoint& pt, const std::string& path,
                               const std::string& message) {
  std::size_t blamed = 0;
  for (std::size_t k = 0; k < p.values.size(); ++k) {
    const std::string& key = p.values[k].first;
    std::string target = key;
    for (const ScenarioKey& s : kScenarioKeys)
      if (key == s.key) target = std::string(s.table) + "." + s.field;
    if (message.find(target + ":") != std::string::npos) {
      blamed = k;
      break;
    }
  }
  fail(path, p.lines[blamed], p.where_prefix + ".\"" + p.values[blamed].first + "\"",
       fmt::format("point {} {}: {}", pt.index, pt.values.dump(), strip_location(message)));
}

// Point i expanded and checked (values and combination). Points that differ only in machine
// values share their scenario through `scenarios`.
SweepPoint expand_point(const RawPoint& p, std::size_t i, const std::string& path,
                        const toml::table& head, SweepFile& sw,
                        std::map<std::string, Scenario>& scenarios) {
  SweepPoint pt;
  pt.index = i;
  pt.values = nlohmann::json::object();
  PointPatches patches = sort_values(p, pt, path, sw);
  if (!patches.platform_patch.empty())
    pt.overrides.platform_patch = std::make_shared<const toml::table>(patches.platform_patch);
  if (patches.base.empty())
    fail(path, head.source().begin.line, "sweep.scenario",
         "missing (the base scenario file, relative to the sweep file, here or as a key)");
  try {
    // the scenario checks n against the platform's nodes: its topology and size matter
    std::ostringstream shape;
    for (const char* t : {"topology", "platform"})
      if (const toml::table* pt_table = patches.platform_patch[t].as_table())
        shape << t << *pt_table;
    if (std::find(sw.scenario_files.begin(), sw.scenario_files.end(), patches.base) ==
        sw.scenario_files.end())
      sw.scenario_files.push_back(patches.base);
    const std::string signature =
        patches.base + "|" + patches.scenario_values.dump() + "|" + shape.str();
    auto it = scenarios.find(signature);
    if (it == scenarios.end())
      it = scenarios
               .emplace(signature, load_scenario(patches.base, &patches.scenario_patch,
                                                 pt.overrides.platform_patch.get()))
               .first;
    pt.scenario = it->second;
    // a sweep over platforms is a what-if: under the "auto" rule every platform takes its
    // datasheet network, so its points compare like with like (case_setup.cpp)
    pt.overrides.platform_whatif =
        std::find(sw.keys.begin(), sw.keys.end(), "platform") != sw.keys.end();
    pt.machine = resolve_machine(pt.scenario, pt.overrides); // the machine's values, checked
    for (int n : pt.scenario.run.n)
      check_fits(pt.machine, n, pt.scenario.run.processors_per_node);
    if (pt.dag) {
      if (!pt.machine.platform.topology.star())
        throw std::invalid_argument(fmt::format(
            "model \"dag\": the dag model knows the star topology only (platform {} is a {})",
            pt.machine.platform.name, pt.machine.platform.topology.kind));
      pt.machine.model = "dag";
      pt.machine.noise = false;
      pt.machine.seeds = 1;
    }
  } catch (const std::exception& e) {
    point_failed(p, pt, path, e.what());
  }
  return pt;
}

// Everything the results depend on besides the code: the sweep, its scenarios, and the
// platform and calibration files its points use.
std::string sweep_fingerprint(const std::string& path, const SweepFile& sw) {
  std::vector<std::string> files = sw.scenario_files;
  for (const SweepPoint& pt : sw.points)
    for (const std::string& f : {pt.machine.platform.file, pt.machine.calibration.file})
      if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  std::string bytes = file_bytes(path);
  for (const std::string& f : files)
    bytes += f + '\n' + file_bytes(f);
  return fmt::format("{:016x}", fnv1a64(bytes.data(), bytes.size()));
}

} // namespace

SweepFile load_sweep(const std::string& path) {
  toml::table root;
  try {
    root = sim::parse_toml_file(path, "sweep file");
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
  SweepFile sw;
  sw.path = path;
  const SweepHead head = read_head(root, path, sw);
  std::vector<RawPoint> raw;
  if (const toml::node* g = root.get("grid")) raw = grid_points(*g, path, head.combine);
  if (const toml::node* pts = root.get("point"))
    for (RawPoint& p : explicit_points(*pts, path))
      raw.push_back(std::move(p));
  if (raw.empty())
    fail(path, head.table->source().begin.line, "sweep",
         "nothing to vary: give a [grid] of lists or [[point]] tables");
  if (raw.size() > kMaxPoints)
    fail(path, head.table->source().begin.line, "sweep",
         fmt::format("more than {} points", kMaxPoints));
  for (const RawPoint& p : raw)
    for (const auto& [key, v] : p.values)
      if (std::find(sw.keys.begin(), sw.keys.end(), key) == sw.keys.end()) sw.keys.push_back(key);
  // every point expanded and checked before anything runs
  std::map<std::string, Scenario> scenarios;
  for (std::size_t i = 0; i < raw.size(); ++i)
    sw.points.push_back(expand_point(raw[i], i, path, *head.table, sw, scenarios));
  sw.fingerprint = sweep_fingerprint(path, sw);
  return sw;
}

} // namespace sortlast::app
