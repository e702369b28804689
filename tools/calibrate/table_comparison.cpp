#include "tools/calibrate/table_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

namespace sortlast::app {

namespace {
const std::vector<std::string> kParts{"cpy", "syn", "com", "cal", "fin", "all"};

std::map<std::string, nlohmann::json> cases_by_method(const nlohmann::json& results, int n) {
  std::map<std::string, nlohmann::json> m;
  for (const auto& c : results["cases"])
    if (c["n"].get<int>() == n) m[c["method"].get<std::string>()] = c;
  return m;
}

nlohmann::json error_summary(const nlohmann::json& rows, bool calibration) {
  nlohmann::json s;
  for (const std::string& part : kParts) {
    double sum = 0, worst = 0;
    int count = 0;
    for (const auto& r : rows) {
      if (r["calibration"].get<bool>() != calibration) continue;
      const double e = std::fabs(r["relative_error"][part].get<double>());
      sum += e;
      worst = std::max(worst, e);
      ++count;
    }
    s[part] = {{"mean_abs", count ? sum / count : 0.0}, {"max_abs", worst}, {"rows", count}};
  }
  return s;
}

double gap(const std::map<std::string, double>& t, const char* from, const char* to) {
  const auto a = t.find(from), b = t.find(to);
  if (a == t.end() || b == t.end() || a->second <= 0) return std::nan("");
  return b->second / a->second - 1.0;
}
} // namespace

nlohmann::json compare_with_reference(const nlohmann::json& results, const ReferenceTable& ref) {
  const auto ours = cases_by_method(results, ref.n);
  std::vector<std::string> cal_rows =
      results["machine"]["calibration_rows"].get<std::vector<std::string>>();
  nlohmann::json rows = nlohmann::json::array();
  std::map<std::string, double> our_all, paper_all;
  for (const std::string& name : ref.order) {
    const auto it = ours.find(name);
    if (it == ours.end()) continue;
    nlohmann::json row;
    row["method"] = name;
    row["calibration"] = std::find(cal_rows.begin(), cal_rows.end(), name) != cal_rows.end();
    for (const std::string& part : kParts) {
      const double o = it->second["breakdown_ms"][part].get<double>(),
                   p = ref.rows.at(name).part(part);
      row["ours_ms"][part] = o;
      row["paper_ms"][part] = p;
      row["relative_error"][part] = p > 0 ? o / p - 1.0 : 0.0;
    }
    our_all[name] = row["ours_ms"]["all"];
    paper_all[name] = row["paper_ms"]["all"];
    rows.push_back(row);
  }
  nlohmann::json c;
  c["rows"] = rows;
  c["held_out"] = error_summary(rows, false);
  c["calibration"] = error_summary(rows, true);
  // the calibration's own cross-validation: each row's T_all from a fit on all the others
  double loo_sum = 0, loo_worst = 0;
  int loo_rows = 0;
  for (const auto& l :
       results["machine"].value("calibration_leave_one_out", nlohmann::json::array())) {
    const double e = std::fabs(l["predicted_ms"].get<double>() / l["paper_ms"].get<double>() - 1.0);
    loo_sum += e;
    loo_worst = std::max(loo_worst, e);
    ++loo_rows;
  }
  c["leave_one_out"] = {{"mean_abs", loo_rows ? loo_sum / loo_rows : 0.0},
                        {"max_abs", loo_worst},
                        {"rows", loo_rows}};
  auto order = [](const std::map<std::string, double>& t) {
    std::vector<std::string> names;
    for (const auto& [k, v] : t)
      names.push_back(k);
    std::stable_sort(names.begin(), names.end(),
                     [&](const auto& a, const auto& b) { return t.at(a) > t.at(b); });
    return names;
  };
  c["ranking"] = {{"ours", order(our_all)}, {"paper", order(paper_all)}};
  // pairs in the same order in both rankings (Kendall's concordance)
  int concordant = 0, pairs = 0;
  for (const auto& [a, oa] : our_all)
    for (const auto& [b, ob] : our_all)
      if (a < b) {
        ++pairs;
        concordant += ((oa - ob) * (paper_all[a] - paper_all[b]) > 0) ? 1 : 0;
      }
  c["ranking"]["concordant_pairs"] = concordant;
  c["ranking"]["pairs"] = pairs;
  const std::pair<const char*, const char*> gaps[] = {{"BS", "BSLBR"},
                                                      {"BSLBR", "BSLMBR"},
                                                      {"BSLMBR", "BSLMBRC"},
                                                      {"BS", "BSBRC"},
                                                      {"BSLBR", "BSLBRC"}};
  for (const auto& [from, to] : gaps)
    c["gaps"].push_back({{"from", from},
                         {"to", to},
                         {"ours", gap(our_all, from, to)},
                         {"paper", gap(paper_all, from, to)}});
  return c;
}

std::string format_comparison(const nlohmann::json& results, const nlohmann::json& c,
                              const ReferenceTable& ref) {
  std::string s;
  const auto& m = results["machine"];
  s += fmt::format("Table 2 reproduction: {} n = {}, platform {}, model {}, costs {}\n",
                   results["cases"].empty() ? "" : results["cases"][0]["volume"].get<std::string>(),
                   ref.n, m["platform"].get<std::string>(), m["model"].get<std::string>(),
                   m["calibration_file"].get<std::string>());
  s += fmt::format("reference: {}   (* = row used for calibration; all other rows are held out)\n",
                   ref.file);
  s += "simulated milliseconds, means over processors and views; rows in the paper's order\n\n";
  s += fmt::format("{:<9} {:<6}", "method", "");
  for (const std::string& p : kParts)
    s += fmt::format(" {:>8}", "T_" + p);
  s += "\n";
  for (const auto& r : c["rows"]) {
    const std::string name =
        r["method"].get<std::string>() + (r["calibration"].get<bool>() ? " *" : "");
    s += fmt::format("{:<9} {:<6}", name, "ours");
    for (const std::string& p : kParts)
      s += fmt::format(" {:>8.2f}", r["ours_ms"][p].get<double>());
    s += fmt::format("\n{:<9} {:<6}", "", "paper");
    for (const std::string& p : kParts)
      s += fmt::format(" {:>8.2f}", r["paper_ms"][p].get<double>());
    s += fmt::format("\n{:<9} {:<6}", "", "error");
    for (const std::string& p : kParts) // rounded first, so that no "-0%" is printed
      s += fmt::format(" {:>7.0f}%", std::round(100 * r["relative_error"][p].get<double>()) + 0.0);
    s += "\n";
  }
  auto summary = [&](const char* key, const char* title) {
    const auto& h = c[key];
    if (h["all"]["rows"].get<int>() == 0) return;
    s += fmt::format(
        "\n{} ({} rows): mean |error| of T_all {:.0f} %, worst {:.0f} %; per part mean |error|:",
        title, h["all"]["rows"].get<int>(), 100 * h["all"]["mean_abs"].get<double>(),
        100 * h["all"]["max_abs"].get<double>());
    for (const std::string& p : kParts)
      if (p != "all") s += fmt::format(" T_{} {:.0f} %", p, 100 * h[p]["mean_abs"].get<double>());
  };
  summary("held_out", "HELD-OUT");
  summary("calibration", "calibration");
  if (c["leave_one_out"]["rows"].get<int>() > 0)
    s += fmt::format("\nleave-one-row-out ({} rows, each predicted by a fit on all the others; "
                     "from the calibration file): mean |error| of T_all {:.0f} %, worst {:.0f} %",
                     c["leave_one_out"]["rows"].get<int>(),
                     100 * c["leave_one_out"]["mean_abs"].get<double>(),
                     100 * c["leave_one_out"]["max_abs"].get<double>());
  // a fitted constant on its bound means the scene or the model is wrong: say so, one line
  if (!m["calibration_rows"].empty()) {
    const auto on_bound =
        m.value("calibration_at_bound", nlohmann::json::array()).get<std::vector<std::string>>();
    s += on_bound.empty() ? std::string("\ncalibration: no fitted constant on a bound")
                          : fmt::format("\ncalibration ON A BOUND (scene or model wrong): {}",
                                        fmt::join(on_bound, "; "));
  }
  s += fmt::format("\n\nranking by T_all, slowest first: ours  {}\n",
                   fmt::join(c["ranking"]["ours"].get<std::vector<std::string>>(), " > "));
  s += fmt::format("                                 paper {}\n",
                   fmt::join(c["ranking"]["paper"].get<std::vector<std::string>>(), " > "));
  s += fmt::format("pairs in the same order: {} of {}\n",
                   c["ranking"]["concordant_pairs"].get<int>(), c["ranking"]["pairs"].get<int>());
  s += "relative change of T_all:";
  for (const auto& g : c["gaps"])
    s += fmt::format("  {} -> {}: ours {:+.0f} %, paper {:+.0f} %;", g["from"].get<std::string>(),
                     g["to"].get<std::string>(), 100 * g["ours"].get<double>(),
                     100 * g["paper"].get<double>());
  s += "\n";
  return s;
}

} // namespace sortlast::app
