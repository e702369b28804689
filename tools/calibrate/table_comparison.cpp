#include "tools/calibrate/table_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <map>

namespace sortlast::app {

namespace {
ErrorSummary error_summary(const std::vector<ComparisonRow>& rows, bool calibration) {
  ErrorSummary s;
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i) {
    double sum = 0, worst = 0;
    int count = 0;
    for (const ComparisonRow& r : rows) {
      if (r.calibration != calibration) continue;
      const double e = std::fabs(r.relative_error[i]);
      sum += e;
      worst = std::max(worst, e);
      ++count;
    }
    s.parts[i] = {count ? sum / count : 0.0, worst, count};
  }
  return s;
}

double gap(const std::map<std::string, double>& t, const char* from, const char* to) {
  const auto a = t.find(from), b = t.find(to);
  if (a == t.end() || b == t.end() || a->second <= 0) return std::nan("");
  return b->second / a->second - 1.0;
}

Ranking ranking(const std::map<std::string, double>& our_all,
                const std::map<std::string, double>& paper_all) {
  auto order = [](const std::map<std::string, double>& t) {
    std::vector<std::string> names;
    names.reserve(t.size());
    for (const auto& [k, v] : t)
      names.push_back(k);
    std::stable_sort(names.begin(), names.end(),
                     [&](const auto& a, const auto& b) { return t.at(a) > t.at(b); });
    return names;
  };
  Ranking r{order(our_all), order(paper_all)};
  for (const auto& [a, oa] : our_all)
    for (const auto& [b, ob] : our_all)
      if (a < b) {
        ++r.pairs;
        r.concordant_pairs += ((oa - ob) * (paper_all.at(a) - paper_all.at(b)) > 0) ? 1 : 0;
      }
  return r;
}

// {PART: {"mean_abs", "max_abs", "rows"}}.
nlohmann::json to_json(const ErrorSummary& s) {
  nlohmann::json j;
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
    j[kBreakdownParts[i]] = s.parts[i];
  return j;
}
} // namespace

nlohmann::json to_json(const TableComparison& c) {
  return {{"rows", c.rows},
          {"held_out", to_json(c.held_out)},
          {"calibration", to_json(c.calibration)},
          {"leave_one_out", c.leave_one_out},
          {"ranking", c.ranking},
          {"gaps", c.gaps}};
}

TableComparison compare_with_reference(const ScenarioResults& results, const ReferenceTable& ref) {
  std::map<std::string, const CaseResult*> ours;
  for (const CaseResult& c : results.cases)
    if (c.n == ref.n) ours[c.method] = &c;
  const std::vector<std::string>& cal_rows = results.machine.calibration.rows;
  TableComparison c;
  std::map<std::string, double> our_all, paper_all;
  for (const std::string& name : ref.order) {
    const auto it = ours.find(name);
    if (it == ours.end()) continue;
    ComparisonRow row;
    row.method = name;
    row.calibration = std::find(cal_rows.begin(), cal_rows.end(), name) != cal_rows.end();
    for (std::size_t i = 0; i < kBreakdownPartCount; ++i) {
      const double o = it->second->breakdown_ms[i], p = ref.rows.at(name).part(kBreakdownParts[i]);
      row.ours_ms[i] = o;
      row.paper_ms[i] = p;
      row.relative_error[i] = p > 0 ? o / p - 1.0 : 0.0;
    }
    our_all[name] = row.ours_ms.all();
    paper_all[name] = row.paper_ms.all();
    c.rows.push_back(row);
  }
  c.held_out = error_summary(c.rows, false);
  c.calibration = error_summary(c.rows, true);
  double loo_sum = 0;
  for (const auto& l : results.machine.calibration.leave_one_out) {
    const double e = std::fabs(l.predicted_ms / l.paper_ms - 1.0);
    loo_sum += e;
    c.leave_one_out.max_abs = std::max(c.leave_one_out.max_abs, e);
    ++c.leave_one_out.rows;
  }
  c.leave_one_out.mean_abs = c.leave_one_out.rows ? loo_sum / c.leave_one_out.rows : 0.0;
  c.ranking = ranking(our_all, paper_all);
  for (const auto& [from, to] : {std::pair{"BS", "BSLBR"},
                                 {"BSLBR", "BSLMBR"},
                                 {"BSLMBR", "BSLMBRC"},
                                 {"BS", "BSBRC"},
                                 {"BSLBR", "BSLBRC"}})
    c.gaps.push_back({from, to, gap(our_all, from, to), gap(paper_all, from, to)});
  return c;
}

namespace {
// One method's three lines: ours, the paper's, and the relative error.
std::string format_row(const ComparisonRow& r) {
  std::string s = fmt::format("{:<9} {:<6}", r.method + (r.calibration ? " *" : ""), "ours");
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
    s += fmt::format(" {:>8.2f}", r.ours_ms[i]);
  s += fmt::format("\n{:<9} {:<6}", "", "paper");
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
    s += fmt::format(" {:>8.2f}", r.paper_ms[i]);
  s += fmt::format("\n{:<9} {:<6}", "", "error");
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i) // rounded first: no "-0%" is printed
    s += fmt::format(" {:>7.0f}%", std::round(100 * r.relative_error[i]) + 0.0);
  return s + "\n";
}

// The error summaries, the leave-one-out line and whether a fitted constant is on a bound.
std::string format_errors(const ScenarioResults& results, const TableComparison& c) {
  std::string s;
  auto summary = [&](const ErrorSummary& h, const char* title) {
    if (h.all().rows == 0) return;
    s += fmt::format(
        "\n{} ({} rows): mean |error| of T_all {:.0f} %, worst {:.0f} %; per part mean |error|:",
        title, h.all().rows, 100 * h.all().mean_abs, 100 * h.all().max_abs);
    for (std::size_t i = 0; i + 1 < kBreakdownPartCount; ++i)
      s += fmt::format(" T_{} {:.0f} %", kBreakdownParts[i], 100 * h.parts[i].mean_abs);
  };
  summary(c.held_out, "HELD-OUT");
  summary(c.calibration, "calibration");
  if (c.leave_one_out.rows > 0)
    s += fmt::format("\nleave-one-row-out ({} rows, each predicted by a fit on all the others; "
                     "from the calibration file): mean |error| of T_all {:.0f} %, worst {:.0f} %",
                     c.leave_one_out.rows, 100 * c.leave_one_out.mean_abs,
                     100 * c.leave_one_out.max_abs);
  // a fitted constant on its bound means the scene or the model is wrong: say so, one line
  const sim::Calibration& cal = results.machine.calibration;
  if (!cal.rows.empty())
    s += cal.at_bound.empty() ? std::string("\ncalibration: no fitted constant on a bound")
                              : fmt::format("\ncalibration ON A BOUND (scene or model wrong): {}",
                                            fmt::join(cal.at_bound, "; "));
  return s;
}
} // namespace

std::string format_comparison(const ScenarioResults& results, const TableComparison& c,
                              const ReferenceTable& ref) {
  std::string s;
  const MachineSpec& m = results.machine;
  s += fmt::format("Table 2 reproduction: {} n = {}, platform {}, model {}, costs {}\n",
                   results.cases.empty() ? "" : results.cases[0].volume, ref.n, m.platform.name,
                   m.model, m.calibration.file);
  s += fmt::format("reference: {}   (* = row used for calibration; all other rows are held out)\n",
                   ref.file);
  s += "simulated milliseconds, means over processors and views; rows in the paper's order\n\n";
  s += fmt::format("{:<9} {:<6}", "method", "");
  for (const char* p : kBreakdownParts)
    s += fmt::format(" {:>8}", std::string("T_") + p);
  s += "\n";
  for (const ComparisonRow& r : c.rows)
    s += format_row(r);
  s += format_errors(results, c);
  s += fmt::format("\n\nranking by T_all, slowest first: ours  {}\n",
                   fmt::join(c.ranking.ours, " > "));
  s +=
      fmt::format("                                 paper {}\n", fmt::join(c.ranking.paper, " > "));
  s += fmt::format("pairs in the same order: {} of {}\n", c.ranking.concordant_pairs,
                   c.ranking.pairs);
  s += "relative change of T_all:";
  for (const MethodGap& g : c.gaps)
    s += fmt::format("  {} -> {}: ours {:+.0f} %, paper {:+.0f} %;", g.from, g.to, 100 * g.ours,
                     100 * g.paper);
  return s + "\n";
}

} // namespace sortlast::app
