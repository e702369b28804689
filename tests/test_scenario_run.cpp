// End to end: `sortlast run` on a reduced Table 2 scenario, checking the breakdown's
// invariants, the image, the traffic, and that a replay from the work traces is identical.
#include "reference.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

namespace {
nlohmann::json run_scenario_cli(const std::string& out, const std::string& cache) {
  const std::string cmd = fmt::format(
      "{} run {}/tests/data/table2_reduced.toml --jobs 2 --out {} --cache-dir {} > {}.log 2>&1",
      SORTLAST_PROGRAM, SORTLAST_SOURCE_DIR, out, cache, out);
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
    const double sum = b["cpy"].get<double>() + b["syn"].get<double>() + b["com"].get<double>() +
                       b["cal"].get<double>() + b["fin"].get<double>();
    REQUIRE(sum == Approx(b["all"].get<double>()).epsilon(1e-12));
    REQUIRE(c["t_all_spread_ms"].get<double>() <=
            1e-9 * b["all"].get<double>()); // same T_all everywhere
    REQUIRE(c["image_max_abs_error"].get<double>() <= sortlast::over_error_bound(8));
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

  // the second run replays the recorded work traces: identical results but for wall times
  nlohmann::json second = run_scenario_cli(dir + "/second.json", dir + "/cache");
  drop_wall_fields(first);
  drop_wall_fields(second);
  REQUIRE(first.dump() == second.dump());
}
