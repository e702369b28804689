#include "tools/study/expectations.hpp"

#include "compositing/method.hpp"
#include "sim/model/toml_file.hpp"
#include "tools/study/reference_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

namespace sortlast::app {

namespace {
// "T_all" or "all" -> its index in kBreakdownParts.
std::optional<std::size_t> part_index(std::string name) {
  if (name.rfind("T_", 0) == 0) name = name.substr(2);
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
    if (name == kBreakdownParts[i]) return i;
  return std::nullopt;
}

std::string part_name(std::size_t p) {
  return std::string("T_") + kBreakdownParts[p];
}

std::size_t read_part(sim::TomlReader& r, const char* key, std::size_t fallback) {
  const auto p = r.get<std::string>(key, "a part: T_cpy, T_syn, T_com, T_cal, T_fin or T_all");
  if (!p) return fallback;
  const auto i = part_index(*p);
  if (!i)
    r.fail(r.node(key), key,
           fmt::format("'{}': expected T_cpy, T_syn, T_com, T_cal, T_fin or T_all", *p));
  return *i;
}

std::string read_method(sim::TomlReader& r, const char* key) {
  const auto m = r.get<std::string>(key, "a method name");
  if (!m) r.fail(nullptr, key, "missing (a method name)");
  try {
    method_by_name(*m);
  } catch (const std::invalid_argument& e) {
    r.fail(r.node(key), key, e.what());
  }
  return *m;
}

Expectation read_one(sim::TomlReader& r, const std::filesystem::path& dir) {
  Expectation e;
  e.line = int(r.table().source().begin.line);
  const char* kinds[] = {"max_ms",          "min_ms",         "rank",    "faster",
                         "image_error_max", "bytes_sent_max", "baseline"};
  std::vector<std::string> present;
  for (const char* k : kinds)
    if (r.table().get(k)) present.emplace_back(k);
  if ((r.table().get("max_ms") || r.table().get("min_ms")) && present.size() == 2 &&
      r.table().get("max_ms") && r.table().get("min_ms"))
    present = {"max_ms"}; // a bound may have both ends
  if (present.size() != 1)
    r.fail(nullptr, present.empty() ? "max_ms" : present[1],
           present.empty() ? "no check: expected one of max_ms/min_ms (with part), rank, faster, "
                             "image_error_max, bytes_sent_max or baseline"
                           : fmt::format("two checks in one entry ({} and {}): one a [[expect]]",
                                         present[0], present[1]));
  if (auto name = r.get<std::string>("name", "a string")) e.name = *name;
  if (auto t = r.get<double>("tolerance", "a relative slack >= 0")) {
    if (!(*t >= 0) || !std::isfinite(*t)) r.fail(r.node("tolerance"), "tolerance", "expected >= 0");
    e.tolerance = *t;
  }
  if (r.table().get("method")) e.method = read_method(r, "method");
  if (auto n = r.get<int>("n", "a processor count")) {
    if (*n < 1) r.fail(r.node("n"), "n", "expected a processor count >= 1");
    e.n = *n;
  }
  const std::string kind = present[0];
  if (kind == "max_ms" || kind == "min_ms") {
    e.kind = Expectation::Kind::Bound;
    e.part = read_part(r, "part", kAllPart);
    e.max = r.get<double>("max_ms", "milliseconds");
    e.min = r.get<double>("min_ms", "milliseconds");
  } else if (kind == "rank") {
    e.kind = Expectation::Kind::Rank;
    e.part = read_part(r, "part", kAllPart);
    const toml::array* a = r.node("rank")->as_array();
    if (!a || a->size() < 2) r.fail(r.node("rank"), "rank", "expected two or more method names");
    for (const toml::node& m : *a) {
      if (!m.is_string()) r.fail(&m, "rank", "expected method names, fastest first");
      try {
        method_by_name(*m.value<std::string>());
      } catch (const std::invalid_argument& err) {
        r.fail(&m, "rank", err.what());
      }
      e.rank.push_back(*m.value<std::string>());
    }
  } else if (kind == "faster") {
    e.kind = Expectation::Kind::Faster;
    e.part = read_part(r, "part", kAllPart);
    e.faster = read_method(r, "faster");
    e.than = read_method(r, "than");
    if (auto b = r.get<double>("by_at_least", "a ratio >= 1")) {
      if (!(*b > 0) || !std::isfinite(*b))
        r.fail(r.node("by_at_least"), "by_at_least", "expected a ratio > 0");
      e.by_at_least = *b;
    }
  } else if (kind == "image_error_max") {
    e.kind = Expectation::Kind::Image;
    e.max = r.get<double>("image_error_max", "a number >= 0");
  } else if (kind == "bytes_sent_max") {
    e.kind = Expectation::Kind::Bytes;
    e.max = r.get<double>("bytes_sent_max", "bytes");
  } else {
    e.kind = Expectation::Kind::Baseline;
    e.baseline =
        (dir / *r.get<std::string>("baseline", "a results file")).lexically_normal().string();
    e.slower_at_most =
        r.get<double>("slower_at_most", "a relative slowdown, e.g. 0.05").value_or(0.0);
    if (!(e.slower_at_most >= 0))
      r.fail(r.node("slower_at_most"), "slower_at_most", "expected a relative slowdown >= 0");
    if (const toml::node* ps = r.node("parts")) {
      const toml::array* a = ps->as_array();
      if (!a || a->empty()) r.fail(ps, "parts", "expected a list of parts");
      for (const toml::node& p : *a) {
        const auto i = p.is_string() ? part_index(*p.value<std::string>()) : std::nullopt;
        if (!i) r.fail(&p, "parts", "expected T_cpy, T_syn, T_com, T_cal, T_fin or T_all");
        e.parts.push_back(*i);
      }
    } else {
      for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
        e.parts.push_back(i);
    }
  }
  for (const std::optional<double>* v : {&e.max, &e.min})
    if (*v && (!std::isfinite(**v) || **v < 0))
      r.fail(nullptr, kind, "expected a finite number >= 0");
  if ((e.kind == Expectation::Kind::Rank || e.kind == Expectation::Kind::Faster) && !e.n)
    r.fail(nullptr, "n", "missing (the processor count the methods are compared at)");
  r.reject_unknown();
  if (e.name.empty()) { // made from its keys, so a report line says what it checks
    const std::string where =
        (e.method ? " " + *e.method : std::string()) + (e.n ? fmt::format(" n = {}", *e.n) : "");
    switch (e.kind) {
    case Expectation::Kind::Bound:
      e.name = fmt::format("{}{}{}{}", part_name(e.part), where,
                           e.min ? fmt::format(" >= {} ms", *e.min) : "",
                           e.max ? fmt::format(" <= {} ms", *e.max) : "");
      break;
    case Expectation::Kind::Rank:
      e.name =
          fmt::format("{} rank at n = {}: {}", part_name(e.part), *e.n, fmt::join(e.rank, " < "));
      break;
    case Expectation::Kind::Faster:
      e.name = fmt::format("{} at least {}x faster than {} at n = {} ({})", e.faster, e.by_at_least,
                           e.than, *e.n, part_name(e.part));
      break;
    case Expectation::Kind::Image:
      e.name = fmt::format("image error{} <= {:g}", where, *e.max);
      break;
    case Expectation::Kind::Bytes:
      e.name = fmt::format("bytes sent a processor{} <= {:g}", where, *e.max);
      break;
    case Expectation::Kind::Baseline:
      e.name = fmt::format("no part more than {:g} % slower than {}", 100 * e.slower_at_most,
                           std::filesystem::path(e.baseline).filename().string());
      break;
    }
  }
  return e;
}

bool matches(const Expectation& e, const CaseResult& c) {
  return (!e.method || method_by_name(*e.method).name == method_by_name(c.method).name) &&
         (!e.n || *e.n == c.n);
}

const CaseResult* find_case(const std::vector<CaseResult>& cases, const std::string& method,
                            int n) {
  const std::string canonical = method_by_name(method).name;
  for (const CaseResult& c : cases)
    if (c.n == n && method_by_name(c.method).name == canonical) return &c;
  return nullptr;
}

double bytes_sent(const CaseResult& c) {
  double b = 0;
  for (const RoundBytes& r : c.stages)
    b += r.bytes_mean;
  return b;
}

std::string label(const CaseResult& c) {
  return fmt::format("{} n = {}", c.method, c.n);
}

ExpectationOutcome evaluate_one(const Expectation& e, const std::vector<CaseResult>& cases) {
  ExpectationOutcome o{e.name, true, "", "", ""};
  const double slack = 1.0 + e.tolerance;
  auto each_case = [&](auto&& check) {
    int seen = 0;
    for (const CaseResult& c : cases)
      if (matches(e, c)) {
        ++seen;
        check(c);
      }
    if (seen == 0) {
      o.passed = false;
      o.detail = "no case of the run matches (method and n)";
    }
  };
  switch (e.kind) {
  case Expectation::Kind::Bound:
  case Expectation::Kind::Image:
  case Expectation::Kind::Bytes: {
    const bool ms = e.kind == Expectation::Kind::Bound;
    const char* unit = ms ? " ms" : e.kind == Expectation::Kind::Bytes ? " B" : "";
    // the worst case decides: the largest value against a max, the smallest against a min
    double worst_hi = -1, worst_lo = 1e300;
    std::string hi_case, lo_case;
    each_case([&](const CaseResult& c) {
      const double v = ms                                   ? c.breakdown_ms[e.part]
                       : e.kind == Expectation::Kind::Image ? c.image_max_abs_error
                                                            : bytes_sent(c);
      if (v > worst_hi) worst_hi = v, hi_case = label(c);
      if (v < worst_lo) worst_lo = v, lo_case = label(c);
    });
    if (!o.detail.empty()) break;
    std::vector<std::string> measured, bound;
    if (e.max) {
      measured.push_back(fmt::format("{:.6g}{} ({})", worst_hi, unit, hi_case));
      bound.push_back(
          fmt::format("<= {:g}{}{}", *e.max, unit,
                      e.tolerance > 0 ? fmt::format(" (+{:g} %)", 100 * e.tolerance) : ""));
      if (worst_hi > *e.max * slack) o.passed = false;
    }
    if (e.min) {
      measured.push_back(fmt::format("{:.6g}{} ({})", worst_lo, unit, lo_case));
      bound.push_back(
          fmt::format(">= {:g}{}{}", *e.min, unit,
                      e.tolerance > 0 ? fmt::format(" (-{:g} %)", 100 * e.tolerance) : ""));
      if (worst_lo < *e.min / slack) o.passed = false;
    }
    o.measured = fmt::format("{}", fmt::join(measured, ", "));
    o.bound = fmt::format("{}", fmt::join(bound, ", "));
    break;
  }
  case Expectation::Kind::Rank: {
    std::vector<std::string> values;
    double previous = -1;
    for (const std::string& m : e.rank) {
      const CaseResult* c = find_case(cases, m, *e.n);
      if (!c) {
        o.passed = false;
        o.detail = fmt::format("{} at n = {} is not in the run", m, *e.n);
        break;
      }
      const double v = c->breakdown_ms[e.part];
      values.push_back(fmt::format("{} {:.6g} ms", m, v));
      if (previous >= 0 && v * slack < previous) o.passed = false; // slower than the next
      previous = v;
    }
    o.measured = fmt::format("{}", fmt::join(values, ", "));
    o.bound =
        "fastest first" +
        (e.tolerance > 0 ? fmt::format(" (ties within {:g} %)", 100 * e.tolerance) : std::string());
    break;
  }
  case Expectation::Kind::Faster: {
    const CaseResult* a = find_case(cases, e.faster, *e.n);
    const CaseResult* b = find_case(cases, e.than, *e.n);
    if (!a || !b) {
      o.passed = false;
      o.detail = fmt::format("{} at n = {} is not in the run", !a ? e.faster : e.than, *e.n);
      break;
    }
    const double ratio = b->breakdown_ms[e.part] / a->breakdown_ms[e.part];
    o.measured = fmt::format("{:.3f}x ({} {:.6g} ms, {} {:.6g} ms)", ratio, e.faster,
                             a->breakdown_ms[e.part], e.than, b->breakdown_ms[e.part]);
    o.bound = fmt::format(">= {:g}x", e.by_at_least);
    o.passed = ratio * slack >= e.by_at_least;
    break;
  }
  case Expectation::Kind::Baseline: {
    std::vector<CaseResult> base;
    try {
      base = read_results_cases(e.baseline);
    } catch (const std::runtime_error& err) {
      o.passed = false;
      o.detail = err.what();
      break;
    }
    double worst = -1e300;
    std::string where;
    int compared = 0;
    for (const CaseResult& c : cases) {
      if (!matches(e, c)) continue;
      const CaseResult* b = find_case(base, c.method, c.n);
      if (!b) continue;
      ++compared;
      for (std::size_t p : e.parts) {
        const double ref = b->breakdown_ms[p];
        if (ref <= 0) continue;
        const double change = c.breakdown_ms[p] / ref - 1.0;
        if (change > worst)
          worst = change, where = fmt::format("{} {}: {:.6g} ms against {:.6g}", label(c),
                                              part_name(p), c.breakdown_ms[p], ref);
      }
    }
    if (compared == 0) {
      o.passed = false;
      o.detail = fmt::format("no case of the run is in {}", e.baseline);
      break;
    }
    o.measured = fmt::format("{:+.2f} % at worst ({}; {} cases)", 100 * worst, where, compared);
    o.bound = fmt::format("<= +{:g} %", 100 * (e.slower_at_most + e.tolerance));
    o.passed = worst <= e.slower_at_most + e.tolerance;
    break;
  }
  }
  return o;
}
} // namespace

std::vector<Expectation> read_expectations(const std::string& file, const toml::table& root) {
  std::vector<Expectation> out;
  const toml::node* n = root.get("expect");
  if (!n) return out;
  sim::TomlReader top(file, root, "");
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) top.fail(n, "expect", "expected [[expect]] tables");
  const auto dir = std::filesystem::path(file).parent_path();
  for (std::size_t k = 0; k < a->size(); ++k) {
    sim::TomlReader r = top.nested(*(*a)[k].as_table(), fmt::format("expect[{}]", k + 1));
    out.push_back(read_one(r, dir));
  }
  return out;
}

std::vector<ExpectationOutcome> evaluate_expectations(const std::vector<Expectation>& expectations,
                                                      const std::vector<CaseResult>& cases) {
  std::vector<ExpectationOutcome> out;
  out.reserve(expectations.size());
  for (const Expectation& e : expectations)
    out.push_back(evaluate_one(e, cases));
  return out;
}

std::vector<CaseResult> read_results_cases(const std::string& file) {
  const nlohmann::json doc = load_results_json(file);
  std::vector<CaseResult> cases;
  for (std::size_t i = 0; i < doc["cases"].size(); ++i) {
    const nlohmann::json& c = doc["cases"][i];
    const std::string key = fmt::format("{}: cases[{}]", file, i);
    if (!c.is_object() || !c.contains("method") || !c["method"].is_string() || !c.contains("n") ||
        !c["n"].is_number_integer() || !c.contains("breakdown_ms") ||
        !c["breakdown_ms"].is_object())
      throw std::runtime_error(key + ": expected method, n and breakdown_ms");
    // as reference_from_results: 64 bits and range-checked, so 2^32 + 8 is not read as 8
    const long long n = c["n"].get<long long>();
    if (n < 1 || n > 4096)
      throw std::runtime_error(
          fmt::format("{}.n: {} is not a processor count in [1, 4096]", key, n));
    CaseResult r;
    r.method = c["method"].get<std::string>();
    r.n = static_cast<int>(n);
    for (std::size_t p = 0; p < kBreakdownPartCount; ++p) {
      const nlohmann::json& v = c["breakdown_ms"].value(kBreakdownParts[p], nlohmann::json());
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
        throw std::runtime_error(fmt::format(
            "{}.breakdown_ms.{}: expected a finite number >= 0 (ms)", key, kBreakdownParts[p]));
      r.breakdown_ms[p] = v.get<double>();
    }
    cases.push_back(std::move(r));
  }
  return cases;
}

} // namespace sortlast::app
