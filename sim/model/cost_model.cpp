#include "sim/model/cost_model.hpp"

#include "sim/model/toml_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>
#include <toml++/toml.h>

namespace sortlast::sim {

const std::vector<std::string>& cost_parameter_names() {
  static const std::vector<std::string> names{"scan_per_pixel", "copy_per_pixel", "run_encode",
                                              "over_per_pixel", "run_decode",     "row_update"};
  return names;
}

const std::vector<std::string>& codec_cost_parameter_names() {
  static const std::vector<std::string> names{
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
#key "_compress_per_byte", #key "_decompress_per_byte",
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  };
  return names;
}

const std::vector<std::string>& all_cost_parameter_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = cost_parameter_names();
    all.insert(all.end(), codec_cost_parameter_names().begin(), codec_cost_parameter_names().end());
    return all;
  }();
  return names;
}

double& cost_parameter(CostModel& m, const std::string& name) {
  if (name == "scan_per_pixel") return m.scan_per_pixel;
  if (name == "copy_per_pixel") return m.copy_per_pixel;
  if (name == "run_encode") return m.run_encode;
  if (name == "over_per_pixel") return m.over_per_pixel;
  if (name == "run_decode") return m.run_decode;
  if (name == "row_update") return m.row_update;
#define SORTLAST_BYTE_CODEC(Enumerator, label, key)                                                \
  if (name == #key "_compress_per_byte") return m.key##_compress_per_byte;                         \
  if (name == #key "_decompress_per_byte") return m.key##_decompress_per_byte;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  throw std::invalid_argument("unknown cost parameter " + name);
}

namespace {
// [costs]: every parameter given, each in seconds >= 0, and nothing else.
void read_costs(const TomlReader& top, Calibration& c) {
  const toml::table* costs = top.table()["costs"].as_table();
  if (!costs) top.fail_file("missing table [costs]");
  const TomlReader r = top.nested(*costs, "costs");
  const auto& names = all_cost_parameter_names();
  for (auto&& [k, v] : *costs) {
    if (std::find(names.begin(), names.end(), std::string(k.str())) == names.end())
      r.fail(&v, std::string(k.str()), "unknown cost parameter");
    if (!v.is_number() || !std::isfinite(*v.value<double>()) || *v.value<double>() < 0.0)
      r.fail(&v, std::string(k.str()), "expected seconds >= 0");
  }
  for (const std::string& name : names) {
    const toml::node* n = costs->get(name);
    if (!n) r.fail(nullptr, name, "missing");
    cost_parameter(c.costs, name) = *n->value<double>();
  }
}

// [calibration]: how the file was made (the command, the sources, the rows it was fitted to).
void read_provenance(const toml::table& meta, Calibration& c) {
  c.command = meta["command"].value_or(std::string());
  c.compute_host = meta["compute_host"].value_or(std::string());
  c.platform = meta["platform"].value_or(std::string());
  c.codec_costs_source = meta["codec_costs_source"].value_or(std::string());
  c.bounds_source = meta["bounds_source"].value_or(std::string());
  if (const toml::array* lines = meta["at_bound"].as_array())
    for (const toml::node& l : *lines)
      c.at_bound.push_back(l.value_or(std::string()));
  if (const toml::array* rows = meta["rows"].as_array())
    for (const toml::node& r : *rows)
      c.rows.push_back(r.value_or(std::string()));
}

// [bounds]: a [low, high] interval in seconds per fitted cost parameter.
void read_bounds(const TomlReader& r, Calibration& c) {
  const auto& names = cost_parameter_names();
  for (auto&& [k, v] : r.table()) {
    const std::string name(k.str());
    if (std::find(names.begin(), names.end(), name) == names.end())
      r.fail(&v, name,
             fmt::format("not a fitted cost parameter (one of {})", fmt::join(names, ", ")));
    const auto interval = read_interval(v, true);
    if (!interval) r.fail(&v, name, "expected [low, high] in seconds, >= 0, low <= high");
    c.bounds[name] = *interval;
  }
}

// [leave_one_out]: per held-out row, [paper ms, predicted ms].
void read_leave_one_out(const TomlReader& r, Calibration& c) {
  for (auto&& [row, v] : r.table()) {
    const toml::array* a = v.as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
      r.fail(&v, std::string(row.str()), "expected [paper ms, predicted ms]");
    c.leave_one_out.push_back(
        {std::string(row.str()), *(*a)[0].value<double>(), *(*a)[1].value<double>()});
  }
}

// [network_override]: the network fitted with the costs, for the platform it was fitted for.
NetworkOverride read_network_override(const TomlReader& top, const toml::table& net) {
  NetworkOverride o;
  o.platform = net["platform"].value_or(std::string());
  if (o.platform.empty())
    top.fail_file("network_override.platform: missing (the platform it was fitted for)");
  o.latency_s = net["latency_s"].value_or(0.0);
  o.bandwidth_Bps = net["bandwidth_Bps"].value_or(0.0);
  if (!(o.latency_s > 0) || !(o.bandwidth_Bps > 0))
    top.fail_file("network_override needs latency_s and bandwidth_Bps > 0");
  return o;
}
} // namespace

Calibration load_calibration(const std::string& file) {
  const toml::table root = parse_toml_file(file, "calibration file");
  const TomlReader top(file, root, "");
  Calibration c;
  c.file = file;
  for (auto&& [k, v] : root)
    if (k != "costs" && k != "calibration" && k != "network_override" && k != "fit" &&
        k != "identifiability" && k != "uncertainty" && k != "held_out" && k != "leave_one_out" &&
        k != "bounds" && k != "network_bounds" && k != "host" && k != "repetitions")
      top.fail(&v, std::string(k.str()), "unknown table");
  read_costs(top, c);
  if (const toml::table* meta = root["calibration"].as_table()) read_provenance(*meta, c);
  if (const toml::table* host = root["host"].as_table()) // calibrate-host: the measured machine
    for (auto&& [k, v] : *host) {
      if (!v.is_string()) top.fail(&v, "host." + std::string(k.str()), "expected a string");
      c.host[std::string(k.str())] = *v.value<std::string>();
    }
  if (c.compute_host.empty() && c.host.count("cpu"))
    c.compute_host = c.host.at("cpu") + ", measured by calibrate-host";
  if (const toml::table* bounds = root["bounds"].as_table())
    read_bounds(top.nested(*bounds, "bounds"), c);
  if (const toml::table* loo = root["leave_one_out"].as_table())
    read_leave_one_out(top.nested(*loo, "leave_one_out"), c);
  if (const toml::table* net = root["network_override"].as_table())
    c.network = read_network_override(top, *net);
  if (c.platform.empty() && c.network) c.platform = c.network->platform;
  return c;
}

} // namespace sortlast::sim
