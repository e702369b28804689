// The case file between `sortlast case` and `sortlast run` (schema 3: named breakdown fields, noise
// seeds, bytes per round), its reader's errors, and the accuracy ladder's registry.
#include "compositing/method.hpp"
#include "compositing/schedules/registry.hpp"
#include "tests/support/naive_packer.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/accuracy/accuracy.hpp"
#include "tools/run/case_runner.hpp"
#include "tools/run/scenario_run.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

using sortlast::testing::TempDir;
namespace app = sortlast::app;

namespace {
// A schema-3 case document of two processors, two rounds and two noise seeds, every number
// distinct.
nlohmann::json two_processor_case() {
  return nlohmann::json::parse(R"({
    "schema": 3, "method": "BS", "n": 2, "view": 0, "seeds": 2,
    "breakdown_ms_per_seed": [
      {"cpy": 5, "syn": 11, "com": 16.5, "cal": 22, "fin": 2.5, "all": 57},
      {"cpy": 6, "syn": 11, "com": 16.5, "cal": 22, "fin": 2.5, "all": 58}],
    "breakdown_ms_per_proc": [
      {"cpy": 1, "syn": 2, "com": 3, "cal": 4, "fin": 5, "all": 15},
      {"cpy": 10, "syn": 20, "com": 30, "cal": 40, "fin": 0, "all": 100}],
    "bytes_per_round_per_proc": [[100, 300], [50, 50]],
    "bytes_sent_total": 500, "bytes_counted_total": 500, "image_max_abs_error": 0.001,
    "nonblank_final": 7, "nonblank_p0_mean": 3, "trace_replayed": false, "wall_s": 0.5})");
}

// The typed case document of a JSON one, as `sortlast run` reads a case file.
app::CaseDocument typed(const nlohmann::json& j) {
  return app::case_document_from_json(j, "test");
}

std::string error_of(const std::string& path) {
  try {
    app::read_case_document(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST_CASE("case file: another schema is rejected with a message naming the file", "[results]") {
  const TempDir dir("case-schema");
  // what `sortlast case` wrote before schema 2: positional arrays and no "schema"
  const std::string old = dir.write("old.json", R"({"method": "BS", "n": 2, "view": 0,
      "breakdown_ms_per_proc": [[1, 2, 3, 4, 5, 15], [10, 20, 30, 40, 0, 100]],
      "bytes_per_stage_per_proc": [[100, 300]], "bytes_sent_total": 400,
      "bytes_counted_total": 400, "image_max_abs_error": 0, "nonblank_final": 1,
      "nonblank_p0_mean": 1, "trace_replayed": false, "wall_s": 0.1})");
  std::string e = error_of(old);
  INFO(e);
  REQUIRE(e.rfind(old + ": ", 0) == 0);
  REQUIRE(e.find("schema 1") != std::string::npos);
  REQUIRE(e.find("expected 3") != std::string::npos);

  nlohmann::json j = two_processor_case();
  j["schema"] = 4;
  const std::string newer = dir.write("newer.json", j.dump());
  e = error_of(newer);
  INFO(e);
  REQUIRE(e.rfind(newer + ": ", 0) == 0);
  REQUIRE(e.find("schema 4, expected 3") != std::string::npos);
  // schema 2 had no noise seeds
  j = two_processor_case();
  j["schema"] = 2;
  const std::string before_noise = dir.write("before_noise.json", j.dump());
  REQUIRE(error_of(before_noise).find("schema 2, expected 3") != std::string::npos);
  j = two_processor_case();
  j.erase("breakdown_ms_per_seed");
  const std::string no_seeds = dir.write("no_seeds.json", j.dump());
  REQUIRE(error_of(no_seeds).find("\"breakdown_ms_per_seed\"") != std::string::npos);

  j = two_processor_case();
  j["schema"] = "3"; // a string is not the schema number
  const std::string text = dir.write("text.json", j.dump());
  REQUIRE(error_of(text).rfind(text + ": ", 0) == 0);

  // schema 3 but a part missing, or rounds not of n processors: named, with the file
  j = two_processor_case();
  j["breakdown_ms_per_proc"][1].erase("cal");
  const std::string no_cal = dir.write("no_cal.json", j.dump());
  e = error_of(no_cal);
  INFO(e);
  REQUIRE(e.rfind(no_cal + ": ", 0) == 0);
  REQUIRE(e.find("\"cal\" in breakdown_ms_per_proc[1]") != std::string::npos);
  j = two_processor_case();
  j["bytes_per_round_per_proc"][1] = {50};
  const std::string short_round = dir.write("short_round.json", j.dump());
  e = error_of(short_round);
  INFO(e);
  REQUIRE(e.find("bytes_per_round_per_proc[1]") != std::string::npos);

  // the scalars are typed too: a string error, a fractional byte count, a negative total
  j = two_processor_case();
  j["image_max_abs_error"] = "small";
  const std::string text_error = dir.write("text_error.json", j.dump());
  REQUIRE(error_of(text_error) == text_error + ": case file has no number \"image_max_abs_error\"");
  j = two_processor_case();
  j["bytes_per_round_per_proc"][0][1] = 300.5;
  const std::string half_byte = dir.write("half_byte.json", j.dump());
  REQUIRE(error_of(half_byte) ==
          half_byte + ": case file bytes_per_round_per_proc[0] holds 300.5, not a byte count");
  j = two_processor_case();
  j["bytes_sent_total"] = -1;
  const std::string negative = dir.write("negative.json", j.dump());
  REQUIRE(error_of(negative) ==
          negative + ": case file has no count (an integer >= 0) \"bytes_sent_total\"");
  j = two_processor_case();
  j["seeds"] = 3; // but two draws listed
  const std::string seeds = dir.write("seeds.json", j.dump());
  REQUIRE(error_of(seeds).find("seeds = 3 but 2 entries") != std::string::npos);

  const std::string broken = dir.write("broken.json", "{\"schema\": 3,");
  REQUIRE(error_of(broken).rfind(broken + ": case file is not valid JSON", 0) == 0);
  REQUIRE(error_of(dir.file("absent.json")).rfind(dir.file("absent.json") + ": ", 0) == 0);

  const std::string good = dir.write("good.json", two_processor_case().dump());
  REQUIRE(error_of(good).empty());
  REQUIRE(app::to_json(app::read_case_document(good)) == two_processor_case());
}

TEST_CASE("case file: the results are aggregated from the named fields", "[results]") {
  app::Scenario sc;
  sc.scene.volume = "blobs";
  app::MachineSpec machine;
  machine.platform.name = "test";
  machine.model = "CM02";
  nlohmann::json second_view = two_processor_case();
  second_view["view"] = 1;
  second_view["breakdown_ms_per_proc"][0]["cpy"] = 3; // view means 2 and 6.5: mean 4.25
  second_view["breakdown_ms_per_proc"][0]["all"] = 17;
  second_view["bytes_per_round_per_proc"] = {{300, 100}, {150, 50}};
  second_view["breakdown_ms_per_seed"][0]["cpy"] = 6; // per seed over views: 5.5 and 6.5
  second_view["breakdown_ms_per_seed"][1]["cpy"] = 7;
  const nlohmann::json c = app::to_json(
      app::aggregate_case(sc, machine, {typed(two_processor_case()), typed(second_view)}));
  INFO(c.dump(1));
  const auto& b = c["breakdown_ms"];
  REQUIRE(b["cpy"].get<double>() == Approx((5.5 + 6.5) / 2));
  REQUIRE(b["syn"].get<double>() == Approx(11));
  REQUIRE(b["com"].get<double>() == Approx(16.5));
  REQUIRE(b["cal"].get<double>() == Approx(22));
  REQUIRE(b["fin"].get<double>() == Approx(2.5));
  REQUIRE(b["all"].get<double>() == Approx((57.5 + 58.5) / 2));
  REQUIRE(c["breakdown_ms_per_view"][1]["cpy"].get<double>() == Approx(6.5));
  REQUIRE(c["t_all_spread_ms"].get<double>() == Approx(85)); // view 0: 100 - 15
  // per round: the results file keeps the name "stages"
  REQUIRE(c["stages"].size() == 2);
  REQUIRE(c["stages"][0]["bytes_max"].get<double>() == Approx(300));
  REQUIRE(c["stages"][0]["bytes_mean"].get<double>() == Approx(200));
  REQUIRE(c["stages"][0]["bytes_std"].get<double>() == Approx(100));
  REQUIRE(c["stages"][1]["bytes_max"].get<double>() == Approx(100)); // (50 + 150) / 2
  REQUIRE(c["stages"][1]["bytes_mean"].get<double>() == Approx(75));
  REQUIRE(c["stages"][1]["bytes_std"].get<double>() == Approx(25));
  // both views' simulated and counted totals agree (500 and 500) ...
  REQUIRE(c["bytes_match_counters"].get<bool>());
  // ... and one view that disagrees makes the case say so
  nlohmann::json off_by_one = second_view;
  off_by_one["bytes_counted_total"] = 499;
  REQUIRE_FALSE(app::to_json(app::aggregate_case(
      sc, machine, {typed(two_processor_case()), typed(off_by_one)}))["bytes_match_counters"]
                    .get<bool>());
  REQUIRE(c["image_max_abs_error"].get<double>() == Approx(0.001));
  REQUIRE(c["wall_s"].get<double>() == Approx(1.0));
  // the spread over seeds: sample standard deviation of the per-seed means (same keys)
  REQUIRE(c["seeds"] == 2);
  REQUIRE(c["breakdown_ms_std"]["cpy"].get<double>() == Approx(std::sqrt(0.5)));
  REQUIRE(c["breakdown_ms_std"]["syn"].get<double>() == Approx(0.0).margin(1e-12));
  REQUIRE(c["breakdown_ms_std"]["all"].get<double>() == Approx(std::sqrt(0.5)));
}

namespace {
// `sortlast case` on a small blob scene; the scenario's platform is written by the test (no MPI
// protocol, no cross traffic), so that its times follow the physics of the numbers given here.
constexpr double kLatency = 2e-5, kBandwidth = 5e7; // the TCP window bound is far above it
std::string case_scenario(const TempDir& dir, int n, const std::string& method) {
  const std::string platform = dir.write(
      "net.toml",
      fmt::format("[platform]\nmax_nodes = 8\ncores_per_node = 2\nhost_speed_flops = 1e9\n"
                  "calibration = \"{}/platforms/piii-1ghz.toml\"\n[network]\nbandwidth_Bps = {}\n"
                  "latency_s = {}\nloopback_bandwidth_Bps = 1e9\nloopback_latency_s = 1e-6\n",
                  SORTLAST_SOURCE_DIR, kBandwidth, kLatency));
  return dir.write(fmt::format("tiny{}.toml", n),
                   fmt::format("[scene]\nvolume = \"blobs\"\nsize = [32, 32, 32]\nscreen = [48, "
                               "48]\nviews = 1\n[run]\nn = [{}]\nmethods = [\"{}\"]\nplatform = "
                               "\"{}\"\ncrosstraffic = false\n",
                               n, method, platform));
}
nlohmann::json run_case(const TempDir& dir, const std::string& toml, int n,
                        const std::string& method) {
  const std::string out = dir.file(fmt::format("case{}.json", n));
  const std::string cmd =
      fmt::format("{} case {} --method {} --n {} --view 0 --out {} --cache-dir {} > {}.log 2>&1",
                  SORTLAST_PROGRAM, toml, method, n, out, dir.file("cache"), out);
  REQUIRE(std::system(cmd.c_str()) == 0);
  return app::to_json(app::read_case_document(out));
}
// The naive packer's sizes of the case's subimages, as rendered into the case's cache.
sortlast::naive::PackerResult naive_sizes(const TempDir& dir, const std::string& toml, int n,
                                          const std::string& method) {
  const app::Scenario sc = app::load_scenario(toml);
  app::SceneRenderer renderer(sc.scene, {true, dir.file("cache")});
  const app::RenderedView v = renderer.render(n, 0);
  std::vector<sortlast::Image> dense;
  for (const auto& s : v.subimages)
    dense.push_back(s.to_dense());
  return sortlast::naive::pack_binary_swap(sortlast::method_by_name(method), dense);
}
} // namespace

TEST_CASE("case file: what sortlast case writes reads back with named fields", "[sim]") {
  const TempDir dir("case-roundtrip");
  const std::string toml = case_scenario(dir, 4, "BSLMBRC");
  const nlohmann::json j = run_case(dir, toml, 4, "BSLMBRC");
  INFO(j.dump(1));
  REQUIRE(j["schema"] == app::kCaseSchema);
  REQUIRE(j["method"] == "BSLMBRC");
  REQUIRE(j["n"] == 4);
  REQUIRE_FALSE(j.contains("bytes_per_stage_per_proc"));
  const auto& procs = j["breakdown_ms_per_proc"];
  REQUIRE(procs.size() == 4);
  double last_all = -1;
  for (const auto& p : procs) {
    REQUIRE(p.is_object());
    REQUIRE(p.size() == 6);
    REQUIRE(p["all"].get<double>() > 0);
    if (last_all >= 0) REQUIRE(p["all"].get<double>() == Approx(last_all)); // T_fin evens out
    last_all = p["all"].get<double>();
  }
  // the bytes of every processor and round against the naive packer on the same subimages
  const auto naive = naive_sizes(dir, toml, 4, "BSLMBRC");
  const auto& bytes = j["bytes_per_round_per_proc"];
  REQUIRE(bytes.size() == 2); // log2 4 rounds
  double total = 0;
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    REQUIRE(bytes[k].size() == 4);
    for (std::size_t r = 0; r < 4; ++r) {
      INFO("round " << k + 1 << " processor " << r);
      REQUIRE(bytes[k][r].get<std::uint64_t>() ==
              naive.sent[r][k].header + naive.sent[r][k].payload);
      total += bytes[k][r].get<double>();
    }
  }
  REQUIRE(total == j["bytes_sent_total"].get<double>());
  REQUIRE(j["bytes_counted_total"].get<double>() == total);

  // and `sortlast run`'s aggregation of it
  const app::Scenario sc = app::load_scenario(toml);
  const nlohmann::json c =
      app::to_json(app::aggregate_case(sc, app::resolve_machine(sc, {}), {typed(j)}));
  REQUIRE(c["stages"].size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    double mean = 0, max = 0;
    for (std::size_t r = 0; r < 4; ++r) {
      const double b = double(naive.sent[r][k].header + naive.sent[r][k].payload);
      mean += b / 4;
      max = std::max(max, b);
    }
    REQUIRE(c["stages"][k]["bytes_mean"].get<double>() == Approx(mean).epsilon(1e-12));
    REQUIRE(c["stages"][k]["bytes_max"].get<double>() == max);
  }
  REQUIRE(c["bytes_match_counters"].get<bool>());
  REQUIRE(c["breakdown_ms"]["all"].get<double>() == Approx(last_all));
}

TEST_CASE("case file: two processors' times follow latency + bytes / bandwidth", "[sim]") {
  // Oracle: the physics of one exchange between two nodes with nothing else on the wire. Both
  // processors post their header when both have packed (the later one sets the start), each
  // direction takes L + size / B, then the data likewise; the one that packed first waited the
  // difference. Sizes from the naive packer, L and B from the platform file written above.
  const TempDir dir("case-physics");
  for (const std::string method : {"BS", "BSLMBRC", "BSBRC"}) {
    INFO(method);
    const std::string toml = case_scenario(dir, 2, method);
    const nlohmann::json j = run_case(dir, toml, 2, method);
    const auto naive = naive_sizes(dir, toml, 2, method);
    const auto& a = naive.sent[0][0];
    const auto& b = naive.sent[1][0];
    const double header = double(std::max(a.header, b.header)),
                 payload = double(std::max(a.payload, b.payload));
    REQUIRE(payload > 0); // the blobs are not blank
    const double com_ms =
        1e3 * ((kLatency + header / kBandwidth) + (kLatency + payload / kBandwidth));
    const auto& p = j["breakdown_ms_per_proc"];
    const double t_all = std::max(p[0]["all"].get<double>(), p[1]["all"].get<double>());
    const double start = std::max(p[0]["cpy"].get<double>(), p[1]["cpy"].get<double>());
    double max_cal = 0;
    for (int r = 0; r < 2; ++r)
      max_cal = std::max(max_cal, p[r]["cal"].get<double>());
    for (int r = 0; r < 2; ++r) {
      INFO("processor " << r << ": " << p[r].dump());
      REQUIRE(p[r]["com"].get<double>() == Approx(com_ms).epsilon(1e-9));
      // the wait is the partner's extra packing time, nothing else
      REQUIRE(p[r]["syn"].get<double>() ==
              Approx(start - p[r]["cpy"].get<double>()).margin(1e-9 * t_all));
      // the end: both start the exchange together, the slower composite sets T_all
      REQUIRE(p[r]["all"].get<double>() == Approx(start + com_ms + max_cal).epsilon(1e-9));
      REQUIRE(p[r]["fin"].get<double>() ==
              Approx(max_cal - p[r]["cal"].get<double>()).margin(1e-9 * t_all));
    }
    REQUIRE(j["bytes_per_round_per_proc"][0][0].get<double>() == double(a.header + a.payload));
    REQUIRE(j["bytes_per_round_per_proc"][0][1].get<double>() == double(b.header + b.payload));
  }
}

TEST_CASE("accuracy: the registry is the ladder and rejects unknown names", "[results]") {
  const std::vector<std::string> expected{"analytic-p0model", "analytic",     "dag", "simgrid-CM02",
                                          "simgrid-LV08",     "simgrid-SMPI", "ns3"};
  REQUIRE(app::ladder_models() == expected);
  REQUIRE(app::ladder().size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO(expected[i]);
    const app::LadderModel& m = app::ladder()[i];
    REQUIRE(m.name == expected[i]);
    REQUIRE_FALSE(m.description.empty());
    REQUIRE(m.predict != nullptr);
    REQUIRE(&app::ladder_model(expected[i]) == &m);
  }
  const std::string listed = "expected some of analytic-p0model, analytic, dag, simgrid-CM02, "
                             "simgrid-LV08, simgrid-SMPI, ns3";
  for (const std::string bad : {"bogus", "ns-3", "CM02", "DAG", ""}) {
    INFO(bad);
    try {
      app::ladder_model(bad);
      FAIL("accepted");
    } catch (const std::invalid_argument& e) {
      REQUIRE(std::string(e.what()) ==
              fmt::format("--models: unknown model '{}': {}", bad, listed));
    }
  }
  // run_accuracy checks every name before it loads or runs anything
  app::AccuracyOptions o;
  o.models = {"dag", "simgrid-XY"};
  app::Scenario nothing; // no platform, no scene: any work would fail otherwise
  REQUIRE_THROWS_WITH(app::run_accuracy(nothing, o),
                      "--models: unknown model 'simgrid-XY': " + listed);
}
