#include "tools/study/reference_table.hpp"

#include "compositing/codecs/codec.hpp"
#include "compositing/method.hpp"
#include "sim/model/toml_file.hpp"
#include "tools/study/case_result.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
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
  const sim::TomlReader r(file, root, "");
  for (auto&& [k, v] : root) // a misspelt key would otherwise be ignored
    if (k != "scenario" && k != "n" && k != "rows")
      r.fail(&v, std::string(k.str()), "unknown key (expected scenario, n and [rows])");
  const toml::node* scenario = root.get("scenario");
  if (!scenario || !scenario->is_string())
    r.fail(scenario, "scenario", "missing (path of the scenario, a string)");
  t.scenario = (std::filesystem::path(file).parent_path() / *scenario->value<std::string>())
                   .lexically_normal()
                   .string();
  if (const toml::node* n = root.get("n")) {
    // integers only: toml++ converts a float to int64 unchecked (n = 6.4e48 was UB, fuzz_reference)
    const auto v = n->is_integer() ? n->value<std::int64_t>() : std::nullopt;
    if (!v || *v < 1 || *v > 4096)
      r.fail(n, "n", "expected the processor count of the rows, in [1, 4096]");
    t.n = static_cast<int>(*v);
    t.n_line = n->source().begin.line;
  }
  const toml::node* rows_node = root.get("rows");
  const toml::table* rows = rows_node ? rows_node->as_table() : nullptr;
  if (!rows || rows->empty()) r.fail(rows_node, "rows", "missing table of method rows");
  std::vector<std::pair<std::uint32_t, std::string>> in_file_order; // TOML tables sort by key
  for (auto&& [k, v] : *rows) {
    const std::string name(k.str());
    const auto line = v.source().begin.line;
    try {
      method_by_name(name);
    } catch (const std::invalid_argument& e) {
      r.fail(&v, "rows." + name, e.what());
    }
    const toml::table* cells = v.as_table();
    if (!cells) r.fail(&v, "rows." + name, "expected { cpy = ..., ... }");
    for (auto&& [pk, pv] : *cells)
      if (std::find(std::begin(kBreakdownParts), std::end(kBreakdownParts), pk.str()) ==
          std::end(kBreakdownParts))
        r.fail(&v, "rows." + name + "." + std::string(pk.str()),
               "unknown key (expected cpy, syn, com, cal, fin and all)");
    ReferenceRow row;
    for (const char* part : kBreakdownParts) {
      const auto x = (*cells)[part].value<double>();
      if (!x || !std::isfinite(*x) || *x < 0)
        r.fail(&v, "rows." + name + "." + part, "expected milliseconds >= 0");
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

void check_reference_scenario(const ReferenceTable& ref, const std::vector<int>& scenario_n,
                              const std::string& scenario) {
  if (ref.n != 0 && std::find(scenario_n.begin(), scenario_n.end(), ref.n) == scenario_n.end())
    throw std::runtime_error(fmt::format(
        "{}{}: n: the reference is for n = {}, the scenario {} runs n = {} (a reference table "
        "for another scenario)",
        ref.file, ref.n_line ? fmt::format(":{}", ref.n_line) : "", ref.n, scenario,
        fmt::join(scenario_n, ", ")));
}

nlohmann::json load_results_json(const std::string& file) {
  if (!std::filesystem::exists(file))
    throw std::runtime_error(fmt::format("{}: no such results file", file));
  if (std::filesystem::is_directory(file))
    throw std::runtime_error(
        fmt::format("{}: is a directory, expected a results file (JSON)", file));
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error(
        fmt::format("{}: cannot read results file: {}", file, std::strerror(errno)));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not JSON: {}", file, e.what()));
  }
  if (!j.is_object() || !j.contains("scenario") || !j["scenario"].is_string())
    throw std::runtime_error(fmt::format(
        "{}: scenario: missing (a results file of sortlast run or sortlast-mpi)", file));
  if (!j.contains("cases") || !j["cases"].is_array() || j["cases"].empty())
    throw std::runtime_error(fmt::format("{}: cases: missing or empty", file));
  return j;
}

ReferenceTable reference_from_results(const std::string& file) {
  const nlohmann::json j = load_results_json(file);
  auto fail = [&](const std::string& key, const std::string& what) {
    return std::runtime_error(fmt::format("{}: {}: {}", file, key, what));
  };
  ReferenceTable t;
  t.file = file;
  const std::filesystem::path sc = j["scenario"].get<std::string>();
  t.scenario = sc.string();
  if (!std::filesystem::exists(sc) && sc.is_relative())
    t.scenario = (std::filesystem::path(file).parent_path() / sc).lexically_normal().string();
  for (std::size_t i = 0; i < j["cases"].size(); ++i) {
    const nlohmann::json& c = j["cases"][i];
    const std::string key = fmt::format("cases[{}]", i);
    if (!c.is_object() || !c.contains("method") || !c["method"].is_string() || !c.contains("n") ||
        !c["n"].is_number_integer() || !c.contains("breakdown_ms") ||
        !c["breakdown_ms"].is_object())
      throw fail(key, "expected method, n and breakdown_ms");
    // read as 64 bits and range-checked: get<int> would wrap 2^32 + 8 to 8
    const long long n_read = c["n"].get<long long>();
    if (n_read < 1 || n_read > 4096)
      throw fail(key + ".n", fmt::format("{} is not a processor count in [1, 4096]", n_read));
    const int n = static_cast<int>(n_read);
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
    for (const char* part : kBreakdownParts) {
      const nlohmann::json& v = c["breakdown_ms"].value(part, nlohmann::json());
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
        throw fail(key + ".breakdown_ms." + part, "expected a finite number >= 0 (ms)");
      row.part(part) = v.get<double>();
    }
    if (c.contains("views") &&
        (!c["views"].is_number_integer() || c["views"].get<long long>() < 1 ||
         c["views"].get<long long>() > 1000000))
      throw fail(key + ".views", "expected the number of views averaged, a positive integer");
    const int views = c.contains("views") ? c["views"].get<int>() : 0;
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
