#include "tools/run/sweep_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

namespace sortlast::app {

namespace {

constexpr const char* kParts[] = {"cpy", "syn", "com", "cal", "fin", "all"};

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what) {
  throw std::runtime_error(fmt::format("{}:{}: {}", file, line, what));
}

// A value as the sweep file gives it: numbers in the shortest form, strings bare.
std::string value_text(const nlohmann::json& v) {
  if (v.is_number()) return fmt::format("{:g}", v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

struct Record {
  std::size_t point, line;
  nlohmann::json doc;
};

// The file's records, sorted by point; the head checked to be a sweep's.
std::vector<Record> read_records(const std::string& file, SweepTable& t) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the sweep results", file));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  if (lines.empty()) fail(file, 1, "empty (expected the JSON Lines of `sortlast sweep`)");
  const nlohmann::json head = nlohmann::json::parse(lines[0], nullptr, false);
  if (!head.is_object() || !head.contains("sortlast_sweep") || !head["keys"].is_array())
    fail(file, 1,
         "not a sweep's results: expected the head line of `sortlast sweep --out FILE.jsonl` "
         "({\"sortlast_sweep\": 1, \"keys\": [...], ...})");
  t.sweep = head.value("sweep", std::string());
  t.points_declared = head.value("points", std::size_t{0});
  for (const auto& k : head["keys"])
    if (k.is_string() && k != "method" && k != "n") t.axes.push_back(k.get<std::string>());
  std::vector<Record> records;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    nlohmann::json doc = nlohmann::json::parse(lines[i], nullptr, false);
    if (doc.is_discarded() && i + 1 == lines.size()) { // a sweep killed while writing
      t.notes.push_back(fmt::format("line {} is cut short (a stopped sweep): left out", i + 1));
      continue;
    }
    if (!doc.is_object() || !doc["point"].is_number_unsigned() || !doc["values"].is_object() ||
        !doc["cases"].is_array())
      fail(file, i + 1, "expected a point record {\"point\", \"values\", \"cases\"}");
    records.push_back({doc["point"].get<std::size_t>(), i + 1, std::move(doc)});
  }
  std::stable_sort(records.begin(), records.end(),
                   [](const Record& a, const Record& b) { return a.point < b.point; });
  t.points_in_file = records.size();
  return records;
}

void rank_row(SweepSummaryRow& row) {
  std::vector<std::pair<double, std::string>> order;
  for (const auto& [m, parts] : row.parts_ms)
    order.emplace_back(parts[5], m);
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k)
    row.rank[order[k].second] = static_cast<int>(k + 1);
  row.fastest = order.empty() ? std::string() : order.front().second;
}

// The winner of a row: the fastest method, or of the pair (the faster of the two).
std::string winner(const SweepSummaryRow& r, const std::vector<std::string>& pair) {
  if (pair.empty()) return r.fastest;
  const auto a = r.parts_ms.find(pair[0]), b = r.parts_ms.find(pair[1]);
  if (a == r.parts_ms.end() || b == r.parts_ms.end()) return "-";
  return a->second[5] <= b->second[5] ? pair[0] : pair[1];
}

// Where the winner changes between neighbouring values of one axis, the others fixed.
void find_crossovers(SweepTable& t, const std::vector<std::string>& pair) {
  for (std::size_t a = 0; a < t.axes.size(); ++a) {
    // the lines along axis a, by the other values, in the order the points first give them
    std::vector<std::pair<std::string, std::vector<const SweepSummaryRow*>>> lines;
    std::map<std::string, std::size_t> line_of;
    for (const SweepSummaryRow& r : t.rows) {
      std::string others;
      for (std::size_t b = 0; b < t.axes.size(); ++b)
        if (b != a) others += fmt::format("{}={}, ", t.axes[b], r.axis_values[b]);
      others += fmt::format("n={}", r.n);
      const auto [it, added] = line_of.emplace(others, lines.size());
      if (added) lines.emplace_back(others, std::vector<const SweepSummaryRow*>{});
      lines[it->second].second.push_back(&r);
    }
    for (auto& [others, rows] : lines) {
      std::stable_sort(rows.begin(), rows.end(), [&](const auto* x, const auto* y) {
        return x->axis_numbers[a] < y->axis_numbers[a]; // NaN (not a number): file order
      });
      for (std::size_t k = 1; k < rows.size(); ++k) {
        const std::string before = winner(*rows[k - 1], pair), after = winner(*rows[k], pair);
        if (before != after)
          t.crossovers.push_back({t.axes[a], rows[k - 1]->axis_values[a], rows[k]->axis_values[a],
                                  others, before, after});
      }
    }
  }
}

// Axes that take the same value at every row are one axis, named "a,b" (a sweep's tied keys,
// or zipped ones): apart, no line along one of them would hold the other fixed.
void join_tied_axes(SweepTable& t) {
  for (std::size_t a = 0; a < t.axes.size(); ++a)
    for (std::size_t b = a + 1; b < t.axes.size();) {
      const bool tied = std::all_of(t.rows.begin(), t.rows.end(), [&](const SweepSummaryRow& r) {
        return r.axis_values[a] == r.axis_values[b];
      });
      if (!tied || t.rows.empty()) {
        ++b;
        continue;
      }
      t.axes[a] += "," + t.axes[b];
      t.axes.erase(t.axes.begin() + static_cast<std::ptrdiff_t>(b));
      for (SweepSummaryRow& r : t.rows) {
        r.axis_values.erase(r.axis_values.begin() + static_cast<std::ptrdiff_t>(b));
        r.axis_numbers.erase(r.axis_numbers.begin() + static_cast<std::ptrdiff_t>(b));
      }
    }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

} // namespace

SweepTable summarize_sweep(const std::string& jsonl, const std::vector<std::string>& pair) {
  SweepTable t;
  t.file = jsonl;
  t.pair = pair;
  const std::vector<Record> records = read_records(jsonl, t);
  std::map<std::string, std::size_t> row_of; // the row's values and n -> index
  for (const Record& rec : records) {
    SweepSummaryRow proto;
    for (const std::string& axis : t.axes) {
      const nlohmann::json& v =
          rec.doc["values"].contains(axis) ? rec.doc["values"][axis] : nlohmann::json("-");
      proto.axis_values.push_back(value_text(v));
      proto.axis_numbers.push_back(v.is_number() ? v.get<double>()
                                                 : std::numeric_limits<double>::quiet_NaN());
    }
    for (const nlohmann::json& c : rec.doc["cases"]) {
      if (!c.is_object() || !c["method"].is_string() || !c["n"].is_number_integer() ||
          !c["breakdown_ms"].is_object())
        fail(jsonl, rec.line, "expected cases with method, n and breakdown_ms");
      const std::string method = c["method"].get<std::string>();
      const int n = c["n"].get<int>();
      std::string key = fmt::format("n={}", n);
      for (const std::string& v : proto.axis_values)
        key += "|" + v;
      auto it = row_of.find(key);
      if (it == row_of.end()) {
        it = row_of.emplace(key, t.rows.size()).first;
        t.rows.push_back(proto);
        t.rows.back().n = n;
      }
      std::vector<double> parts;
      for (const char* p : kParts)
        parts.push_back(c["breakdown_ms"].value(p, std::numeric_limits<double>::quiet_NaN()));
      t.rows[it->second].parts_ms[method] = parts;
      if (std::find(t.methods.begin(), t.methods.end(), method) == t.methods.end())
        t.methods.push_back(method);
    }
  }
  for (SweepSummaryRow& r : t.rows)
    rank_row(r);
  join_tied_axes(t);
  for (const std::string& m : pair)
    if (std::find(t.methods.begin(), t.methods.end(), m) == t.methods.end())
      throw std::runtime_error(fmt::format("{}: --pair {}: the sweep has no method {} (it has {})",
                                           jsonl, fmt::join(pair, ","), m,
                                           fmt::join(t.methods, ", ")));
  find_crossovers(t, pair);
  return t;
}

std::string format_summary(const SweepTable& t) {
  std::string s = fmt::format("sweep {} ({}): {} of {} points, {} rows (a row: the point's values "
                              "other than method, at one n)\n",
                              t.sweep, t.file, t.points_in_file, t.points_declared, t.rows.size());
  for (const std::string& note : t.notes)
    s += "note: " + note + "\n";
  std::vector<std::size_t> width;
  for (std::size_t a = 0; a < t.axes.size(); ++a) {
    std::size_t w = t.axes[a].size();
    for (const SweepSummaryRow& r : t.rows)
      w = std::max(w, r.axis_values[a].size());
    width.push_back(w);
  }
  for (std::size_t a = 0; a < t.axes.size(); ++a)
    s += fmt::format("{:>{}} ", t.axes[a], width[a]);
  s += fmt::format("{:>5}", "n");
  for (const std::string& m : t.methods)
    s += fmt::format(" {:>14}", m);
  s += "   fastest: T_cpy T_syn T_com T_cal T_fin (ms)\n";
  for (const SweepSummaryRow& r : t.rows) {
    for (std::size_t a = 0; a < t.axes.size(); ++a)
      s += fmt::format("{:>{}} ", r.axis_values[a], width[a]);
    s += fmt::format("{:>5}", r.n);
    for (const std::string& m : t.methods) {
      const auto it = r.parts_ms.find(m);
      s += it == r.parts_ms.end()
               ? fmt::format(" {:>14}", "-")
               : fmt::format(" {:>14}", fmt::format("{:.2f} ({})", it->second[5], r.rank.at(m)));
    }
    const std::vector<double>& p = r.parts_ms.at(r.fastest);
    s += fmt::format("   {}: {:.2f} {:.2f} {:.2f} {:.2f} {:.2f}\n", r.fastest, p[0], p[1], p[2],
                     p[3], p[4]);
  }
  s += "T_all in ms (rank in the row, 1 the fastest)\nfastest:";
  for (const std::string& m : t.methods) {
    const auto wins = std::count_if(t.rows.begin(), t.rows.end(),
                                    [&](const SweepSummaryRow& r) { return r.fastest == m; });
    if (wins > 0) s += fmt::format(" {} in {} of {} rows;", m, wins, t.rows.size());
  }
  s.back() = '\n';
  const std::string what = t.pair.empty()
                               ? std::string("the fastest method")
                               : fmt::format("the faster of {} and {}", t.pair[0], t.pair[1]);
  if (t.crossovers.empty()) {
    s += fmt::format("crossovers: none (no axis changes {} between neighbouring values)\n", what);
  } else {
    s += fmt::format("crossovers ({}): where {} changes between neighbouring values of one axis\n",
                     t.crossovers.size(), what);
    for (const SweepCrossover& c : t.crossovers)
      s += fmt::format("  {} {} -> {} ({}): {} -> {}\n", c.axis, c.from_value, c.to_value, c.others,
                       c.from_method, c.to_method);
  }
  return s;
}

std::string summary_csv(const SweepTable& t) {
  std::string s;
  for (const std::string& a : t.axes)
    s += csv_field(a) + ",";
  s += "n,method,T_cpy_ms,T_syn_ms,T_com_ms,T_cal_ms,T_fin_ms,T_all_ms,rank\n";
  for (const SweepSummaryRow& r : t.rows)
    for (const std::string& m : t.methods) {
      const auto it = r.parts_ms.find(m);
      if (it == r.parts_ms.end()) continue;
      for (const std::string& v : r.axis_values)
        s += csv_field(v) + ",";
      s += fmt::format("{},{}", r.n, csv_field(m));
      for (double p : it->second)
        s += fmt::format(",{:.17g}", p);
      s += fmt::format(",{}\n", r.rank.at(m));
    }
  return s;
}

} // namespace sortlast::app
