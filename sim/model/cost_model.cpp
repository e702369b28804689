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

Calibration load_calibration(const std::string& file) {
  const toml::table root = parse_toml_file(file, "calibration file");
  Calibration c;
  c.file = file;
  for (auto&& [k, v] : root)
    if (k != "costs" && k != "calibration" && k != "network_override" && k != "fit" &&
        k != "identifiability" && k != "uncertainty" && k != "held_out" && k != "leave_one_out" &&
        k != "bounds" && k != "network_bounds")
      throw std::runtime_error(
          fmt::format("{}:{}: {}: unknown table", file, v.source().begin.line, k.str()));
  const toml::table* costs = root["costs"].as_table();
  if (!costs) throw std::runtime_error(fmt::format("{}: missing table [costs]", file));
  for (auto&& [k, v] : *costs) {
    const auto& names = all_cost_parameter_names();
    if (std::find(names.begin(), names.end(), std::string(k.str())) == names.end())
      throw std::runtime_error(fmt::format("{}:{}: costs.{}: unknown cost parameter", file,
                                           v.source().begin.line, k.str()));
    if (!v.is_number() || !std::isfinite(*v.value<double>()) || *v.value<double>() < 0.0)
      throw std::runtime_error(fmt::format("{}:{}: costs.{}: expected seconds >= 0", file,
                                           v.source().begin.line, k.str()));
  }
  for (const std::string& name : all_cost_parameter_names()) {
    const toml::node* n = costs->get(name);
    if (!n)
      throw std::runtime_error(
          fmt::format("{}:{}: costs.{}: missing", file, costs->source().begin.line, name));
    cost_parameter(c.costs, name) = *n->value<double>();
  }
  if (const toml::table* meta = root["calibration"].as_table()) {
    c.command = (*meta)["command"].value_or(std::string());
    c.codec_costs_source = (*meta)["codec_costs_source"].value_or(std::string());
    c.bounds_source = (*meta)["bounds_source"].value_or(std::string());
    if (const toml::array* lines = (*meta)["at_bound"].as_array())
      for (const toml::node& l : *lines)
        c.at_bound.push_back(l.value_or(std::string()));
    if (const toml::array* rows = (*meta)["rows"].as_array())
      for (const toml::node& r : *rows)
        c.rows.push_back(r.value_or(std::string()));
  }
  if (const toml::table* bounds = root["bounds"].as_table())
    for (auto&& [k, v] : *bounds) {
      const auto& names = cost_parameter_names();
      const std::string name(k.str());
      const int line = v.source().begin.line;
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw std::runtime_error(
            fmt::format("{}:{}: bounds.{}: not a fitted cost parameter (one of {})", file, line,
                        name, fmt::join(names, ", ")));
      const auto interval = read_interval(v, true);
      if (!interval)
        throw std::runtime_error(
            fmt::format("{}:{}: bounds.{}: expected [low, high] in seconds, >= 0, low <= high",
                        file, line, name));
      c.bounds[name] = *interval;
    }
  if (const toml::table* loo = root["leave_one_out"].as_table())
    for (auto&& [row, v] : *loo) {
      const toml::array* a = v.as_array();
      if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
        throw std::runtime_error(
            fmt::format("{}:{}: leave_one_out.{}: expected [paper ms, predicted ms]", file,
                        v.source().begin.line, row.str()));
      c.leave_one_out.push_back(
          {std::string(row.str()), *(*a)[0].value<double>(), *(*a)[1].value<double>()});
    }
  if (const toml::table* net = root["network_override"].as_table()) {
    NetworkOverride o;
    o.platform = (*net)["platform"].value_or(std::string());
    if (o.platform.empty())
      throw std::runtime_error(fmt::format(
          "{}: network_override.platform: missing (the platform it was fitted for)", file));
    o.latency_s = (*net)["latency_s"].value_or(0.0);
    o.bandwidth_Bps = (*net)["bandwidth_Bps"].value_or(0.0);
    if (!(o.latency_s > 0) || !(o.bandwidth_Bps > 0))
      throw std::runtime_error(
          fmt::format("{}: network_override needs latency_s and bandwidth_Bps > 0", file));
    c.network = o;
  }
  return c;
}

} // namespace sortlast::sim
