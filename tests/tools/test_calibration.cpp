// `sortlast calibrate` end to end: on breakdowns the model itself generated from known
// parameters it must recover them, through the engine, and it must refuse a parameter set the
// rows cannot determine.
#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

using sortlast::testing::read_text;
using sortlast::testing::TempDir;

namespace {
const char* kMethods[] = {"BS", "BSBRC", "BSLC", "BSLBR", "BSLBRC", "BSLMBR", "BSLMBRC"};
const std::string kPriors = SORTLAST_SOURCE_DIR "/platforms/piii-1ghz-priors.toml";

// A tiny scene, every study method at n = 8; the "paper" is the model at known parameters:
// by default the priors with copy x 1.6, over x 1.8 and 150 MB/s, all inside the bounds of the
// priors file ([prior / 2, 2 x prior]) and the platform's (120-250 MB/s).
struct Synthetic {
  TempDir dir{"calibration-synthetic"};
  std::string reference;
  double copy = 0, over = 0, bandwidth = 150e6;
  explicit Synthetic(double copy_factor = 1.6, double over_factor = 1.8) {
    const toml::table priors = toml::parse_file(kPriors);
    copy = copy_factor * priors["costs"]["copy_per_pixel"].value_or(0.0);
    over = over_factor * priors["costs"]["over_per_pixel"].value_or(0.0);
    std::string costs;
    for (auto&& [k, v] : *priors["costs"].as_table()) {
      const std::string name(k.str());
      const double x = name == "copy_per_pixel"   ? copy
                       : name == "over_per_pixel" ? over
                                                  : *v.value<double>();
      costs += fmt::format("{} = {:.17g}\n", name, x);
    }
    const std::string truth =
        dir.write("truth.toml", "[costs]\n" + costs +
                                    fmt::format("[network_override]\nplatform = \"myrinet2000\"\n"
                                                "latency_s = 7.5e-6\nbandwidth_Bps = {:.17g}\n",
                                                bandwidth));
    std::string methods;
    for (const char* m : kMethods)
      methods += fmt::format("{}\"{}\"", methods.empty() ? "" : ", ", m);
    const std::string scenario = dir.write(
        "tiny.toml", "[scene]\nvolume = \"blobs\"\nsize = [32, 32, 32]\nscreen = [64, 64]\n"
                     "views = 3\n[run]\nn = [8]\nmethods = [" +
                         methods + "]\n");
    const std::string out = dir.file("truth.json");
    const std::string cmd =
        fmt::format("{} run {} --costs {} --out {} --cache-dir {} > {} 2>&1", SORTLAST_PROGRAM,
                    scenario, truth, out, dir.file("cache"), dir.file("run.log"));
    REQUIRE(std::system(cmd.c_str()) == 0);
    const nlohmann::json r = nlohmann::json::parse(read_text(out));
    std::string rows;
    for (const auto& c : r["cases"]) {
      const auto& b = c["breakdown_ms"];
      rows += fmt::format("{} = {{ cpy = {:.17g}, syn = {:.17g}, com = {:.17g}, cal = {:.17g}, "
                          "fin = {:.17g}, all = {:.17g} }}\n",
                          c["method"].get<std::string>(), b["cpy"].get<double>(),
                          b["syn"].get<double>(), b["com"].get<double>(), b["cal"].get<double>(),
                          b["fin"].get<double>(), b["all"].get<double>());
    }
    reference = dir.write("reference.toml", "scenario = \"tiny.toml\"\nn = 8\n[rows]\n" + rows);
  }
  // Runs calibrate with `args`; returns its exit code and fills `log`.
  int calibrate(const std::string& args, const std::string& out, std::string& log,
                const std::string& cache = "cache", const std::string& priors = kPriors) const {
    const std::string cmd = fmt::format(
        "{} calibrate {} --priors {} --out {} --cache-dir {} {} > {} 2>&1", SORTLAST_PROGRAM,
        reference, priors, out, dir.file(cache), args, dir.file("calibrate.log"));
    const int status = std::system(cmd.c_str());
    log = read_text(dir.file("calibrate.log"));
    return WEXITSTATUS(status);
  }
};
} // namespace

TEST_CASE("calibrate recovers the parameters that generated its rows, through the engine",
          "[calibration]") {
  const Synthetic s;
  const std::string out = s.dir.file("fit.toml");
  std::string log;
  REQUIRE(s.calibrate("--rows BS,BSLBR,BSLMBRC,BSLC --network --fit "
                      "copy_per_pixel,over_per_pixel,inv_bandwidth_s_per_B --bootstrap 3 "
                      "--no-cross-validation",
                      out, log) == 0);
  INFO(log);
  const toml::table fit = toml::parse_file(out);
  // the engine's T_com has contention and protocol costs the surrogate lacks: recovered anyway
  CHECK(fit["costs"]["copy_per_pixel"].value_or(0.0) == Approx(s.copy).epsilon(0.01));
  CHECK(fit["costs"]["over_per_pixel"].value_or(0.0) == Approx(s.over).epsilon(0.01));
  CHECK(fit["network_override"]["bandwidth_Bps"].value_or(0.0) ==
        Approx(s.bandwidth).epsilon(0.01));
  // the parameters not fitted keep their priors exactly
  const toml::table priors = toml::parse_file(kPriors);
  CHECK(fit["costs"]["scan_per_pixel"].value_or(-1.0) ==
        priors["costs"]["scan_per_pixel"].value_or(-2.0));
  // (latency is not fitted: the platform file's, as the file says it)
  const toml::table platform = toml::parse_file(SORTLAST_SOURCE_DIR "/platforms/myrinet2000.toml");
  REQUIRE(platform["network"]["latency_s"].value<double>());
  CHECK(fit["network_override"]["latency_s"].value_or(0.0) ==
        *platform["network"]["latency_s"].value<double>());
  // and the file says how far the surrogate was from the engine, and where the cells landed
  CHECK(fit["calibration"]["engine_discrepancy"].value_or(1.0) <= 0.005);
  const toml::array* bs = fit["fit"]["BS_com"].as_array();
  REQUIRE(bs);
  CHECK((*bs)[1].value_or(0.0) == Approx((*bs)[0].value_or(-1.0)).epsilon(0.01));
  CHECK(fit["uncertainty"]["copy_per_pixel"].as_array());
  CHECK(fit["held_out"]["BSBRC"].as_array());
  // inside its bounds: nothing reported on a bound, and the file records the bounds it used
  const toml::array* on_bound = fit["calibration"]["at_bound"].as_array();
  REQUIRE(on_bound);
  CHECK(on_bound->empty());
  CHECK_THAT(log, Catch::Matchers::Contains("no fitted parameter ended on a bound"));
  const toml::array* copy_bounds = fit["bounds"]["copy_per_pixel"].as_array();
  REQUIRE(copy_bounds);
  CHECK((*copy_bounds)[1].value_or(0.0) == 2 * priors["costs"]["copy_per_pixel"].value_or(0.0));
  const toml::array* bw_bounds = fit["network_bounds"]["bandwidth_range_Bps"].as_array();
  REQUIRE(bw_bounds);
  CHECK((*bw_bounds)[0].value_or(0.0) == Approx(120e6));
  CHECK_THAT(fit["calibration"]["bounds_source"].value_or(std::string()),
             Catch::Matchers::Contains("Myrinet-2000"));
}

TEST_CASE("calibrate holds a constant whose truth lies beyond its bound on that bound, and says so",
          "[calibration]") {
  // the "paper" needs copy x 3 (192 ns): the priors' bounds stop the fit at 2 x 64 ns
  const Synthetic s(3.0, 1.0);
  const std::string out = s.dir.file("fit.toml");
  std::string log;
  REQUIRE(s.calibrate("--rows BS,BSLBR,BSLMBRC,BSLC --fit copy_per_pixel,over_per_pixel "
                      "--bootstrap 0 --no-cross-validation",
                      out, log) == 0);
  INFO(log);
  const toml::table fit = toml::parse_file(out);
  const toml::table priors = toml::parse_file(kPriors);
  const double high = 2 * priors["costs"]["copy_per_pixel"].value_or(0.0);
  CHECK(fit["costs"]["copy_per_pixel"].value_or(0.0) == Approx(high).epsilon(1e-12));
  // over's truth is its prior, and the fit stays near it, inside its bounds
  CHECK(fit["costs"]["over_per_pixel"].value_or(0.0) ==
        Approx(priors["costs"]["over_per_pixel"].value_or(0.0)).epsilon(0.25));
  const toml::array* on_bound = fit["calibration"]["at_bound"].as_array();
  REQUIRE(on_bound);
  REQUIRE(on_bound->size() == 1);
  CHECK_THAT((*on_bound)[0].value_or(std::string()),
             Catch::Matchers::StartsWith("copy_per_pixel = 1.28e-07 s on its high bound"));
  CHECK_THAT(log, Catch::Matchers::Contains("ON A BOUND: copy_per_pixel"));
}

TEST_CASE("calibrate without bounds reports no bound, however far the fit goes", "[calibration]") {
  // the priors without their [bounds] table: any value >= 0 is allowed, and copy x 3 is fitted
  const Synthetic s(3.0, 1.0);
  std::string text = read_text(kPriors);
  const auto begin = text.find("\n[bounds]\n"), end = text.find("\n[costs]\n");
  REQUIRE(begin != std::string::npos);
  REQUIRE(end > begin);
  text.erase(begin, end - begin);
  const std::string priors = s.dir.write("unbounded-priors.toml", text);
  const std::string out = s.dir.file("fit.toml");
  std::string log;
  REQUIRE(s.calibrate("--rows BS,BSLBR,BSLMBRC,BSLC --fit copy_per_pixel,over_per_pixel "
                      "--bootstrap 0 --no-cross-validation",
                      out, log, "cache", priors) == 0);
  const toml::table fit = toml::parse_file(out);
  INFO(log);
  CHECK(fit["costs"]["copy_per_pixel"].value_or(0.0) == Approx(s.copy).epsilon(0.01));
  const toml::array* on_bound = fit["calibration"]["at_bound"].as_array();
  REQUIRE(on_bound);
  CHECK(on_bound->empty());
  CHECK_THAT(log, Catch::Matchers::Contains("no fitted parameter ended on a bound"));
}

TEST_CASE("calibrate chooses the identifiable parameters itself, and refuses a set it cannot fit",
          "[calibration][bad-input]") {
  const Synthetic s;
  std::string log;
  // every parameter from one row's three cells: refused, naming the least determined
  CHECK(s.calibrate("--rows BS --network --fit scan_per_pixel,copy_per_pixel,run_encode,"
                    "over_per_pixel,run_decode,row_update,latency_s,inv_bandwidth_s_per_B",
                    s.dir.file("never.toml"), log) == 1);
  CHECK_THAT(log,
             Catch::Matchers::Contains("8 parameters cannot be determined from 3 target cells"));
  CHECK_THAT(log, Catch::Matchers::Contains("fix or tie"));
  CHECK_FALSE(std::ifstream(s.dir.file("never.toml")).good()); // nothing written
  CHECK(s.calibrate("--rows BS --fit no_such_cost", s.dir.file("never.toml"), log) == 1);
  CHECK_THAT(log, Catch::Matchers::Contains("--fit no_such_cost: not a parameter"));
  // left to choose, it fits only what the rows determine, within the condition bound (and, on a
  // cache without the rows' traces, records them first)
  const std::string out = s.dir.file("auto.toml");
  REQUIRE(s.calibrate("--rows BS,BSLMBRC --network --bootstrap 0 --no-cross-validation", out, log,
                      "empty-cache") == 0);
  INFO(log);
  const toml::table fit = toml::parse_file(out);
  const auto* fitted = fit["calibration"]["fitted"].as_array();
  const auto* fixed = fit["calibration"]["fixed_at_prior"].as_array();
  REQUIRE(fitted);
  REQUIRE(fixed);
  CHECK(fitted->size() + fixed->size() == 8);
  CHECK(fitted->size() <= 6); // never more parameters than the six cells
  CHECK(fit["identifiability"]["fitted_condition_at_prior"].value_or(1e9) <=
        fit["identifiability"]["max_condition"].value_or(0.0));
}
