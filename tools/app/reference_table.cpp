#include "reference_table.hpp"

#include "codec.hpp"
#include "method.hpp"
#include "toml_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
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

ReferenceTable reference_from_results(const std::string& file) {
  if (std::filesystem::is_directory(file))
    throw std::runtime_error(fmt::format("{}: a directory, not a results file", file));
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: no such results file", file));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not JSON: {}", file, e.what()));
  }
  auto fail = [&](const std::string& key, const std::string& what) {
    return std::runtime_error(fmt::format("{}: {}: {}", file, key, what));
  };
  if (!j.is_object() || !j.contains("scenario") || !j["scenario"].is_string())
    throw fail("scenario", "missing (a results file of sortlast run or sortlast-mpi)");
  ReferenceTable t;
  t.file = file;
  const std::filesystem::path sc = j["scenario"].get<std::string>();
  t.scenario = sc.string();
  if (!std::filesystem::exists(sc) && sc.is_relative())
    t.scenario = (std::filesystem::path(file).parent_path() / sc).lexically_normal().string();
  if (!j.contains("cases") || !j["cases"].is_array() || j["cases"].empty())
    throw fail("cases", "missing or empty");
  for (std::size_t i = 0; i < j["cases"].size(); ++i) {
    const nlohmann::json& c = j["cases"][i];
    const std::string key = fmt::format("cases[{}]", i);
    if (!c.is_object() || !c.contains("method") || !c["method"].is_string() || !c.contains("n") ||
        !c["n"].is_number_integer() || !c.contains("breakdown_ms") ||
        !c["breakdown_ms"].is_object())
      throw fail(key, "expected method, n and breakdown_ms");
    const int n = c["n"].get<int>();
    if (t.n != 0 && n != t.n)
      throw fail(key + ".n",
                 fmt::format("{}, the cases before have n = {} (one n per table)", n, t.n));
    t.n = n;
    const std::string method = c["method"].get<std::string>();
    try {
      if (is_byte_codec(method_by_name(method).codec)) {
        t.skipped.push_back(method);
        continue;
      }
    } catch (const std::invalid_argument& e) {
      throw fail(key + ".method", e.what());
    }
    if (t.rows.count(method)) throw fail(key + ".method", method + " appears twice");
    ReferenceRow row;
    for (const char* part : {"cpy", "syn", "com", "cal", "fin", "all"}) {
      const nlohmann::json& v = c["breakdown_ms"].value(part, nlohmann::json());
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
        throw fail(key + ".breakdown_ms." + part, "expected a finite number >= 0 (ms)");
      row.part(part) = v.get<double>();
    }
    const int views = c.value("views", 0);
    if (t.views != 0 && views != t.views)
      throw fail(key + ".views", fmt::format("{}, the cases before have {}", views, t.views));
    t.views = views;
    t.order.push_back(method);
    t.rows[method] = row;
  }
  if (t.rows.empty()) throw fail("cases", "no case without a byte codec to fit to");
  return t;
}

} // namespace sortlast::app
