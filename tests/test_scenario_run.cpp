// End to end: `sortlast run` on a reduced Table 2 scenario, checking the breakdown's
// invariants, the image, the traffic, and that a replay from the work traces is identical.
#include "reference.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

namespace {
nlohmann::json run_scenario_cli(const std::string& out, const std::string& cache, int jobs = 2) {
  const std::string cmd = fmt::format(
      "{} run {}/tests/data/table2_reduced.toml --jobs {} --out {} --cache-dir {} > {}.log 2>&1",
      SORTLAST_PROGRAM, SORTLAST_SOURCE_DIR, jobs, out, cache, out);
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(out);
  return nlohmann::json::parse(in);
}

void drop_wall_fields(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("wall_s");
    for (auto& [k, v] : j.items())
      drop_wall_fields(v);
  } else if (j.is_array()) {
    for (auto& v : j)
      drop_wall_fields(v);
  }
}

bool interleaved(const std::string& m) {
  return m.rfind("BSL", 0) == 0;
}
} // namespace

TEST_CASE("reduced Table 2: invariants of the breakdown, image and traffic", "[scenario]") {
  const std::string dir = std::string(SORTLAST_TEST_OUT) + "/scenario-run";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  nlohmann::json first = run_scenario_cli(dir + "/first.json", dir + "/cache");
  REQUIRE(first["cases"].size() == 7);
  double worst_interleaved = 0, best_block = 1e300;
  for (const auto& c : first["cases"]) {
    const std::string m = c["method"];
    INFO(m);
    const auto& b = c["breakdown_ms"];
    // T_all against an independent measure: the slowest processor's end in the timeline of the
    // same case (view 0), not the sum the breakdown defines it as
    const std::string tl = fmt::format("{}/timeline-{}.json", dir, m);
    REQUIRE(std::system(fmt::format("{} timeline {}/tests/data/table2_reduced.toml --n 8 --method "
                                    "{} --view 0 --json {} --cache-dir {}/cache > {}.log 2>&1",
                                    SORTLAST_PROGRAM, SORTLAST_SOURCE_DIR, m, tl, dir, tl)
                            .c_str()) == 0);
    std::ifstream tin(tl);
    const nlohmann::json timeline = nlohmann::json::parse(tin);
    double last_end = 0;
    for (const auto& p : timeline["processors"])
      for (const auto& i : p["intervals"])
        if (i["phase"] != "finish") last_end = std::max(last_end, i["end_ms"].get<double>());
    REQUIRE(c["breakdown_ms_per_view"][0]["all"].get<double>() == Approx(last_end).epsilon(1e-12));
    REQUIRE(c["t_all_spread_ms"].get<double>() <=
            1e-9 * b["all"].get<double>()); // same T_all everywhere
    REQUIRE(c["image_max_abs_error"].get<double>() <= sortlast::tree_composite_bound(8).max_abs());
    REQUIRE(c["bytes_match_counters"].get<bool>());
    REQUIRE(c["stages"].size() == 3);
    for (const auto& s : c["stages"])
      REQUIRE(s["bytes_max"].get<double>() >= s["bytes_mean"].get<double>());
    const double wait = b["syn"].get<double>() + b["fin"].get<double>();
    if (interleaved(m))
      worst_interleaved = std::max(worst_interleaved, wait);
    else
      best_block = std::min(best_block, wait);
  }
  INFO("largest T_syn + T_fin of an interleaved method "
       << worst_interleaved << " ms, smallest of a block method " << best_block << " ms");
  REQUIRE(worst_interleaved < best_block);

  // the second run replays the recorded work traces: identical results but for wall times; so
  // do one job at a time, cold (its own cache) and warm
  nlohmann::json second = run_scenario_cli(dir + "/second.json", dir + "/cache");
  nlohmann::json serial_cold = run_scenario_cli(dir + "/serial-cold.json", dir + "/cache1", 1);
  nlohmann::json serial_warm = run_scenario_cli(dir + "/serial-warm.json", dir + "/cache1", 1);
  // the cold runs ran the kernels on every view, the warm ones replayed every view
  for (const nlohmann::json* j : {&first, &serial_cold})
    for (const auto& c : (*j)["cases"])
      REQUIRE(c["views_replayed"] == 0);
  for (const nlohmann::json* j : {&second, &serial_warm})
    for (const auto& c : (*j)["cases"])
      REQUIRE(c["views_replayed"] == c["views"]);
  for (nlohmann::json* j : {&first, &second, &serial_cold, &serial_warm}) {
    drop_wall_fields(*j);
    for (auto& c : (*j)["cases"])
      c.erase("views_replayed");
  }
  REQUIRE(first.dump() == second.dump());
  REQUIRE(first.dump() == serial_cold.dump());
  REQUIRE(first.dump() == serial_warm.dump());

  // Fig. 9 from the results file
  REQUIRE(
      std::system(
          fmt::format(
              "/usr/bin/python3 {}/tools/plot.py fig9 {}/first.json --png {}/fig9.png > /dev/null",
              SORTLAST_SOURCE_DIR, dir, dir)
              .c_str()) == 0);
  REQUIRE(std::filesystem::exists(dir + "/fig9.png"));
}

TEST_CASE("accuracy ladder on the reduced Table 2: every model reports, dag bounds CM02",
          "[scenario]") {
  const std::string dir = std::string(SORTLAST_TEST_OUT) + "/accuracy-run";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string out = dir + "/accuracy.json";
  const std::string cmd =
      fmt::format("{} accuracy {}/tests/data/table2_reduced.toml --fig11-n 2,8 --jobs 2 --out {} "
                  "--cache-dir {}/cache > {}/log 2>&1",
                  SORTLAST_PROGRAM, SORTLAST_SOURCE_DIR, out, dir, dir);
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(out);
  const nlohmann::json a = nlohmann::json::parse(in);
  std::map<std::string, nlohmann::json> models;
  for (const auto& m : a["models"])
    models[m["model"]] = m;
  for (const char* m :
       {"analytic-p0model", "analytic", "dag", "simgrid-CM02", "simgrid-LV08", "simgrid-SMPI"}) {
    INFO(m);
    REQUIRE(models.count(m) == 1);
    REQUIRE(models[m]["cases"].size() == 7);
    REQUIRE(models[m]["wall_s"].get<double>() >= 0);
    for (const auto& c : models[m]["cases"])
      REQUIRE(std::isfinite(c["error_vs_reference"].get<double>()));
  }
  // ns-3 either ran, and its credibility against the flow model is judged and stated, or it
  // failed (SimGrid's ns-3 binding aborts on some traces) and says so instead of a number
  const std::string ns3_status = models["ns3"].value("status", std::string());
  if (models["ns3"].contains("credible")) {
    if (!models["ns3"]["credible"].get<bool>()) REQUIRE(ns3_status.find("NOT CREDIBLE") == 0);
  } else {
    REQUIRE(ns3_status.find("failed:") == 0);
    REQUIRE(models["ns3"]["cases"].empty());
  }
  for (std::size_t i = 0; i < 7; ++i) // crosstraffic is on: the dag is a lower bound
    REQUIRE(models["dag"]["cases"][i]["breakdown_ms"]["all"].get<double>() <=
            models["simgrid-CM02"]["cases"][i]["breakdown_ms"]["all"].get<double>() * (1 + 1e-9));
  for (const auto& c : models["dag"]["cases"]) { // the critical path ends with the last absorb
    REQUIRE_FALSE(c["critical_path_view0"].empty());
    REQUIRE(c["critical_path_view0"].back()["phase"] == "absorb");
  }
  REQUIRE(a["fig11"].size() == 2);
  for (const auto& f : a["fig11"]) {
    REQUIRE(f["nall_measured"].get<double>() > 0);
    REQUIRE(f["nall_takeuchi_p0_measured"].get<double>() > 0);
  }
  // the plotting tool draws the figures from these files (Debian's python3-matplotlib)
  const std::string plot = fmt::format("/usr/bin/python3 {}/tools/plot.py", SORTLAST_SOURCE_DIR);
  REQUIRE(std::system(
              fmt::format("{} accuracy {} --png {}/acc.png > /dev/null", plot, out, dir).c_str()) ==
          0);
  REQUIRE(std::system(
              fmt::format("{} fig11 {} --png {}/fig11.png > /dev/null", plot, out, dir).c_str()) ==
          0);
  REQUIRE(std::filesystem::file_size(dir + "/acc.png") > 1000);
}
