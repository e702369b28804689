// `sortlast summarize`: a hand-written sweep file whose ranks and crossovers are known.
#include "tools/run/sweep_summary.hpp"

#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <string>

namespace sweep_summary_tests {
using sortlast::app::summarize_sweep;
using sortlast::testing::TempDir;

namespace {
// One point: a method at n = 8 with T_all `all` (the parts are all + 0..4 tenths).
std::string record(int point, double bw, double lat, const char* method, double all) {
  return "{\"point\":" + std::to_string(point) +
         ",\"values\":{\"network.bandwidth_Bps\":" + std::to_string(bw) +
         ",\"network.backbone_bandwidth_Bps\":" + std::to_string(bw) +
         ",\"network.latency_s\":" + std::to_string(lat) + ",\"method\":\"" + method +
         "\"},\"cases\":[{\"method\":\"" + method + "\",\"n\":8,\"breakdown_ms\":{\"cpy\":1," +
         "\"syn\":2,\"com\":3,\"cal\":4,\"fin\":5,\"all\":" + std::to_string(all) + "}}]}\n";
}
const char* kHead = "{\"sortlast_sweep\":1,\"keys\":[\"network.bandwidth_Bps\",\"network."
                    "backbone_bandwidth_Bps\",\"network.latency_s\",\"method\"],\"points\":8,"
                    "\"sweep\":\"s.toml\"}\n";
} // namespace

TEST_CASE("summarize ranks the methods per point and finds where the fastest changes",
          "[sweep][summary]") {
  const TempDir dir("summary");
  // A is faster at the low bandwidth, B at the high one, at both latencies; the file's order
  // is not the points' (a merged or resumed file may be in any order)
  const std::string file = dir.write(
      "s.jsonl", std::string(kHead) + record(3, 1e9, 1e-5, "B", 7) + record(0, 1e6, 1e-6, "A", 10) +
                     record(1, 1e6, 1e-6, "B", 12) + record(2, 1e9, 1e-5, "A", 9) +
                     record(4, 1e6, 1e-5, "A", 11) + record(5, 1e6, 1e-5, "B", 13) +
                     record(6, 1e9, 1e-6, "A", 8) + record(7, 1e9, 1e-6, "B", 6));
  const auto t = summarize_sweep(file);
  // the tied bandwidth keys are one axis; method is a column, not an axis
  REQUIRE(t.axes == std::vector<std::string>{"network.bandwidth_Bps,network.backbone_bandwidth_Bps",
                                             "network.latency_s"});
  REQUIRE(t.methods == std::vector<std::string>{"A", "B"});
  REQUIRE(t.points_in_file == 8);
  REQUIRE(t.rows.size() == 4);
  // rows in point order: (1e6, 1e-6), (1e9, 1e-5), (1e6, 1e-5), (1e9, 1e-6)
  REQUIRE(t.rows[0].fastest == "A");
  REQUIRE(t.rows[0].rank.at("B") == 2);
  REQUIRE(t.rows[1].fastest == "B");
  REQUIRE(t.rows[1].parts_ms.at("B")[5] == 7);
  REQUIRE(t.rows[3].fastest == "B");
  // along bandwidth, at each latency, A -> B; along latency nothing changes
  REQUIRE(t.crossovers.size() == 2);
  for (const auto& c : t.crossovers) {
    REQUIRE(c.axis == t.axes[0]);
    REQUIRE(c.from_method == "A");
    REQUIRE(c.to_method == "B");
    REQUIRE(c.from_value == "1e+06");
    REQUIRE(c.to_value == "1e+09");
  }
  const std::string text = sortlast::app::format_summary(t);
  REQUIRE_THAT(text, Catch::Contains("8 of 8 points, 4 rows"));
  REQUIRE_THAT(text, Catch::Contains("10.00 (1)"));
  REQUIRE_THAT(text, Catch::Contains("crossovers (2)"));
  const std::string csv = sortlast::app::summary_csv(t);
  REQUIRE_THAT(csv, Catch::StartsWith("\"network.bandwidth_Bps,network.backbone_bandwidth_Bps\","
                                      "network.latency_s,n,method,T_cpy_ms"));
  REQUIRE_THAT(csv, Catch::Contains("1e+06,1e-06,8,A,1,2,3,4,5,10,1\n"));
  // a pair's crossovers: the same here, as the sweep has two methods
  REQUIRE(summarize_sweep(file, {"B", "A"}).crossovers.size() == 2);
  REQUIRE_THROWS_WITH(summarize_sweep(file, {"A", "C"}),
                      Catch::Contains("--pair A,C: the sweep has no method C (it has A, B)"));
}

TEST_CASE("summarize refuses what is not a sweep and leaves out a cut-short last line",
          "[sweep][summary]") {
  const TempDir dir("summary-bad");
  REQUIRE_THROWS_WITH(summarize_sweep(dir.write("r.json", "{\"scenario\": \"x\"}\n")),
                      Catch::Contains("r.json:1: not a sweep's results"));
  REQUIRE_THROWS_WITH(summarize_sweep(dir.write("e.jsonl", "")),
                      Catch::Contains("e.jsonl:1: empty"));
  REQUIRE_THROWS_WITH(summarize_sweep(dir.write("m.jsonl", std::string(kHead) + "[1]\n" +
                                                               record(0, 1e6, 1e-6, "A", 1))),
                      Catch::Contains("m.jsonl:2: expected a point record"));
  const std::string cut = record(1, 1e6, 1e-6, "B", 2);
  const auto t = summarize_sweep(
      dir.write("c.jsonl", std::string(kHead) + record(0, 1e6, 1e-6, "A", 1) + cut.substr(0, 30)));
  REQUIRE(t.points_in_file == 1);
  REQUIRE(t.notes.size() == 1);
  REQUIRE_THAT(t.notes[0], Catch::Contains("line 3 is cut short"));
}

} // namespace sweep_summary_tests
