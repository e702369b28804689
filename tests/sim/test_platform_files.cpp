// Platform and calibration files: the shipped ones load, broken ones are named precisely.
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/toml_file.hpp"
#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

using namespace sortlast::sim;
using Catch::Matchers::Contains;
using sortlast::testing::TempDir;

namespace {
const std::string kPlatforms = std::string(SORTLAST_SOURCE_DIR) + "/platforms";
}

TEST_CASE("the shipped platforms and calibrations load", "[platform]") {
  const PlatformSpec m = load_platform("myrinet2000", kPlatforms);
  REQUIRE(m.bandwidth_Bps > 1e8);
  REQUIRE(m.cores_per_node == 2);
  REQUIRE(m.max_nodes >= 64);
  const PlatformSpec f = load_platform("fastethernet", kPlatforms);
  REQUIRE(f.bandwidth_Bps < 2e7);
  REQUIRE(f.latency_s > m.latency_s);
  const Calibration c = load_calibration(m.calibration);
  REQUIRE(c.costs.copy_per_pixel > 0);
  REQUIRE(c.costs.over_per_pixel > 0);
  REQUIRE(load_calibration(kPlatforms + "/piii-1ghz-priors.toml").rows.empty());
}

TEST_CASE("every shipped platform file loads, with its calibration", "[platform]") {
  int platforms = 0;
  for (const auto& e : std::filesystem::directory_iterator(kPlatforms)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() != ".toml" || stem.rfind("piii-", 0) == 0) continue; // calibrations
    INFO(e.path().string());
    const PlatformSpec p = load_platform(stem, kPlatforms); // by name, as --platform NAME
    REQUIRE(p.name == stem);
    REQUIRE(p.max_nodes >= 64);
    REQUIRE(p.latency_s > 0);
    REQUIRE(load_calibration(p.calibration).costs.over_per_pixel > 0);
    ++platforms;
  }
  REQUIRE(platforms == 8); // myrinet2000, fastethernet, 4 presets, 2 fat trees
  const PlatformSpec qdr = load_platform("infiniband-qdr", kPlatforms);
  REQUIRE(qdr.bandwidth_Bps < qdr.backbone_bandwidth_Bps); // MPI level below the 32 Gb/s data rate
  REQUIRE(qdr.topology.star());
  const PlatformSpec ft = load_platform("fat-tree-64-4to1", kPlatforms);
  REQUIRE(ft.topology.kind == "fat-tree");
  REQUIRE(ft.max_nodes == 64);
  const PlatformSpec big = load_platform("fat-tree-1024-4to1", kPlatforms);
  REQUIRE(big.topology.kind == "fat-tree");
  REQUIRE(big.max_nodes == 1024); // 32 leaf switches of 32 nodes
  REQUIRE(ft.topology.oversubscription(1) == 4.0);
  // a name in another case is that platform ("10GbE", as the README writes it)
  CHECK(load_platform("10GbE", kPlatforms).name == "10gbe");
  CHECK(load_platform("Myrinet2000", kPlatforms).bandwidth_Bps ==
        load_platform("myrinet2000", kPlatforms).bandwidth_Bps);
  // the listing of a missing platform names the presets too (not the calibrations)
  REQUIRE_THROWS_WITH(load_platform("nosuch", kPlatforms),
                      Contains("infiniband-hdr") && !Contains("piii-1ghz"));
}

TEST_CASE("broken platform and calibration files are named precisely", "[platform][bad-input]") {
  const TempDir dir("platform");
  REQUIRE_THROWS_WITH(load_platform("nosuch", kPlatforms),
                      Contains("platform 'nosuch'") && Contains("myrinet2000"));
  const std::string base =
      "[platform]\nmax_nodes = 8\ncores_per_node = 2\nhost_speed_flops = 1e9\n[network]\n"
      "bandwidth_Bps = 1e8\nlatency_s = 1e-5\nloopback_bandwidth_Bps = 1e9\nloopback_latency_s = "
      "1e-6\n";
  REQUIRE(load_platform(dir.write("ok.toml", base), kPlatforms).max_nodes == 8);
  REQUIRE_THROWS_WITH(load_platform(dir.write("a.toml", base + "jitter = 3\n"), kPlatforms),
                      Contains("a.toml:10: network.jitter: unknown key"));
  REQUIRE_THROWS_WITH(
      load_platform(dir.write("b.toml", base + "backbone = \"RING\"\n"), kPlatforms),
      Contains("network.backbone: 'RING'"));
  std::string no_bw = base;
  no_bw.replace(no_bw.find("bandwidth_Bps = 1e8\n"), 20, "bandwidth_Bps = -1\n");
  REQUIRE_THROWS_WITH(load_platform(dir.write("c.toml", no_bw), kPlatforms),
                      Contains("c.toml:6: network.bandwidth_Bps: expected a positive number"));
  REQUIRE_THROWS_WITH(check_network_model("ns3"), Contains("expected one of CM02, LV08, SMPI"));
  // the MPI protocol and the noise: every key checked, named with its line
  const PlatformSpec ideal = load_platform(dir.file("ok.toml"), kPlatforms);
  REQUIRE(ideal.mpi.ideal);
  REQUIRE_FALSE(ideal.noise.any());
  const PlatformSpec mpi = load_platform(
      dir.write("m.toml", base + "[mpi]\noverhead_s = 3e-6\neager_threshold_bytes = 16384\n"),
      kPlatforms);
  REQUIRE_FALSE(mpi.mpi.ideal);
  REQUIRE(mpi.mpi.eager(16384));
  REQUIRE_FALSE(mpi.mpi.eager(16385));
  REQUIRE_THROWS_WITH(
      load_platform(dir.write("m1.toml", base + "[mpi]\noverhead_s = 3e-6\n"), kPlatforms),
      Contains("m1.toml:10: mpi.eager_threshold_bytes: missing (bytes)"));
  REQUIRE_THROWS_WITH(
      load_platform(dir.write("m2.toml", base + "[mpi]\neager_threshold_bytes = 1.5\n"),
                    kPlatforms),
      Contains("m2.toml:11: mpi.eager_threshold_bytes: expected an integer >= 0"));
  REQUIRE_THROWS_WITH(
      load_platform(dir.write("m3.toml", base + "[mpi]\neager_threshold_bytes = 1\nrdv = 2\n"),
                    kPlatforms),
      Contains("m3.toml:12: mpi.rdv: unknown key"));
  REQUIRE_THROWS_WITH(
      load_platform(dir.write("n1.toml", base + "[noise]\ndetour_period_s = 1e-3\n"
                                                "detour_duration_s = 2e-3\n"),
                    kPlatforms),
      Contains("n1.toml:12: noise.detour_duration_s: expected less than detour_period_s"));
  REQUIRE_THROWS_WITH(load_platform(dir.write("m4.toml", base + "[mpi]\neager_threshold_bytes = 1\n"
                                                                "control_bytes = 6.5\n"),
                                    kPlatforms),
                      Contains("m4.toml:12: mpi.control_bytes: expected an integer >= 0"));
  REQUIRE_THROWS_WITH(
      load_platform(dir.write("n2.toml", base + "[noise]\ncompute_jitter = -0.1\n"), kPlatforms),
      Contains("n2.toml:11: noise.compute_jitter: expected a number >= 0"));
  REQUIRE_THROWS_WITH(load_calibration(dir.write("k.toml", "[costs]\nscan_per_pixel = 1e-9\n")),
                      Contains("costs.copy_per_pixel: missing"));
  REQUIRE_THROWS_WITH(load_calibration(dir.write("l.toml", "[costs]\nwarp = 1\n")),
                      Contains("costs.warp: unknown"));
  REQUIRE_THROWS_WITH(load_calibration(dir.file("none.toml")),
                      Contains("no such calibration file"));
}

namespace {
// The message a reader's failure raises.
template <class F> std::string failure_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
} // namespace

TEST_CASE("the TOML reader names the file and line and key of every problem", "[platform]") {
  const toml::table t = toml::parse(std::string_view("n = 4294967297\nx = \"a\"\n[sub]\nk = 1\n"),
                                    std::string_view("f.toml"));
  TomlReader r("f.toml", t, "run");
  // an integer that int cannot hold is refused, not wrapped to 1
  REQUIRE(failure_of([&] { r.get<int>("n", "an integer"); }) ==
          "f.toml:1: run.n: expected an integer (got 4294967297, out of range)");
  REQUIRE(r.get<std::int64_t>("n", "an integer") == 4294967297LL);
  REQUIRE(failure_of([&] { r.get<double>("x", "a number"); }) ==
          "f.toml:2: run.x: expected a number");
  // absent: nullopt, or the table's line for a required positive number
  REQUIRE_FALSE(r.get<double>("absent", "a number"));
  REQUIRE(failure_of([&] { r.positive("rate"); }) ==
          "f.toml:1: run.rate: missing (a positive number)");
  // what was not asked for is unknown: "sub" here
  REQUIRE(failure_of([&] { r.reject_unknown(); }) == "f.toml:3: run.sub: unknown key");
  const TomlReader sub = r.nested(*r.subtable("sub"), "run.sub");
  REQUIRE(failure_of([&] { sub.reject_unknown(std::vector<std::string>{"latency_s"}); }) ==
          "f.toml:4: run.sub.k: unknown key");
  // a key within two edits of a known one is suggested; "k" is one from "j"
  REQUIRE(failure_of([&] {
            sub.reject_unknown(std::vector<std::string>{"j", "latency_s"});
          }) == "f.toml:4: run.sub.k: unknown key: did you mean j?");
  // a key patched in by a sweep has no line in this file: the message says none
  toml::table patched;
  patched.insert("zz", 1);
  const TomlReader p("f.toml", patched, "network");
  REQUIRE(failure_of([&] { p.reject_unknown(std::vector<std::string>{}); }) ==
          "f.toml: network.zz: unknown key");
}
