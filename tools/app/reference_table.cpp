#include "reference_table.hpp"

#include "method.hpp"
#include "toml_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <stdexcept>
#include <toml++/toml.h>

namespace sortlast::app {

double ReferenceRow::part(const std::string& name) const {
  return const_cast<ReferenceRow*>(this)->part(name);
}

double& ReferenceRow::part(const std::string& name) {
  if (name == "cpy") return cpy;
  if (name == "syn") return syn;
  if (name == "com") return com;
  if (name == "cal") return cal;
  if (name == "fin") return fin;
  if (name == "all") return all;
  throw std::invalid_argument("unknown breakdown part " + name);
}

ReferenceTable load_reference(const std::string& file) {
  const toml::table root = sim::parse_toml_file(file, "reference file");
  ReferenceTable t;
  t.file = file;
  const auto scenario = root["scenario"].value<std::string>();
  if (!scenario)
    throw std::runtime_error(fmt::format("{}: scenario: missing (path of the scenario)", file));
  t.scenario = (std::filesystem::path(file).parent_path() / *scenario).lexically_normal().string();
  t.n = root["n"].value_or(0);
  const toml::table* rows = root["rows"].as_table();
  if (!rows || rows->empty())
    throw std::runtime_error(fmt::format("{}: rows: missing table of method rows", file));
  std::vector<std::pair<std::uint32_t, std::string>> in_file_order; // TOML tables sort by key
  for (auto&& [k, v] : *rows) {
    const std::string name(k.str());
    const auto line = v.source().begin.line;
    try {
      method_by_name(name);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}:{}: rows.{}: {}", file, line, name, e.what()));
    }
    const toml::table* r = v.as_table();
    if (!r)
      throw std::runtime_error(
          fmt::format("{}:{}: rows.{}: expected {{ cpy = ..., ... }}", file, line, name));
    ReferenceRow row;
    for (const char* part : {"cpy", "syn", "com", "cal", "fin", "all"}) {
      const auto x = (*r)[part].value<double>();
      if (!x || *x < 0)
        throw std::runtime_error(
            fmt::format("{}:{}: rows.{}.{}: expected milliseconds >= 0", file, line, name, part));
      row.part(part) = *x;
    }
    in_file_order.emplace_back(line, name);
    t.rows[name] = row;
  }
  std::sort(in_file_order.begin(), in_file_order.end());
  for (const auto& [line, name] : in_file_order)
    t.order.push_back(name);
  return t;
}

} // namespace sortlast::app
