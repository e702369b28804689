// SimGrid XML platforms as input (issue 28): an exported platform loaded back gives the TOML
// platform's results; a hand-written two-cabinet cluster places processors in host order and its
// slower uplink shows; bad files, too few hosts and the rungs that cannot model a file get one
// line each.
#include "tests/support/json_fields.hpp"
#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

using sortlast::testing::read_text;
using sortlast::testing::TempDir;

namespace xml_platform_test {

int run(const std::string& args, const std::string& log) {
  const int status =
      std::system(fmt::format("{} {} > '{}' 2>&1", SORTLAST_PROGRAM, args, log).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
nlohmann::json doc_of(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}
// The largest relative difference between two runs' per-view breakdowns, case by case.
double largest_difference(const nlohmann::json& a, const nlohmann::json& b) {
  REQUIRE(a["cases"].size() == b["cases"].size());
  double d = 0;
  for (std::size_t c = 0; c < a["cases"].size(); ++c) {
    const auto& va = a["cases"][c]["breakdown_ms_per_view"];
    const auto& vb = b["cases"][c]["breakdown_ms_per_view"];
    REQUIRE(va.size() == vb.size());
    for (std::size_t v = 0; v < va.size(); ++v)
      for (const auto& [part, x] : va[v].items()) {
        const double y = vb[v][part].get<double>();
        d = std::max(d, std::abs(x.get<double>() - y) / std::max(std::abs(y), 1e-12));
      }
  }
  return d;
}
const char* const kDoctype = "<?xml version='1.0'?>\n"
                             "<!DOCTYPE platform SYSTEM \"https://simgrid.org/simgrid.dtd\">\n";

// A small blobs scene, BS and BSLMBRC at n = 8 on 2 views, with `run_extra` in its [run] table:
// run, and its results.
nlohmann::json blobs_frame(const TempDir& dir, const std::string& name,
                           const std::string& run_extra) {
  const std::string toml =
      dir.write(name + ".toml",
                fmt::format("[scene]\nvolume = \"blobs\"\nsize = [48, 48, 48]\nscreen = [96, 96]\n"
                            "views = 2\n[run]\nn = [8]\nmethods = [\"BS\", \"BSLMBRC\"]\n{}",
                            run_extra));
  const std::string out = dir.file(name + ".json");
  REQUIRE(run(fmt::format("run {} --out {} --cache-dir {}", toml, out, dir.file("cache")),
              out + ".log") == 0);
  return doc_of(out);
}

// A one-cluster XML platform of `hosts` hosts with the Pentium III calibration.
std::string cluster_file(int hosts) {
  return fmt::format("{}<platform version=\"4.1\"><zone id=\"z\" routing=\"Full\"><prop "
                     "id=\"sortlast.calibration\" value=\"{}/platforms/piii-1ghz.toml\"/>"
                     "<cluster id=\"c\" prefix=\"c-\" suffix=\"\" radical=\"0-{}\" speed=\"1Gf\" "
                     "bw=\"125MBps\" lat=\"50us\" bb_bw=\"2GBps\" bb_lat=\"0us\"/></zone>"
                     "</platform>\n",
                     kDoctype, SORTLAST_SOURCE_DIR, hosts - 1);
}

TEST_CASE("an exported platform loaded back as XML gives the TOML platform's results",
          "[sim][xml-platform]") {
  const TempDir dir("xml-roundtrip");
  const std::string sc = SORTLAST_SOURCE_DIR "/tests/data/table2_reduced.toml";
  const std::string cache = "--cache-dir " + dir.file("cache");
  const std::string xml = dir.file("machine.xml");
  REQUIRE(run(fmt::format("platform-xml --scenario {} --out {}", sc, xml), xml + ".log") == 0);
  REQUIRE(read_text(xml).find("sortlast.mpi.eager_threshold_bytes") != std::string::npos);
  const std::string toml_out = dir.file("toml.json"), xml_out = dir.file("xml.json");
  REQUIRE(run(fmt::format("run {} --out {} {}", sc, toml_out, cache), toml_out + ".log") == 0);
  REQUIRE(run(fmt::format("run {} --platform {} --out {} {}", sc, xml, xml_out, cache),
              xml_out + ".log") == 0);
  const nlohmann::json t = doc_of(toml_out), x = doc_of(xml_out);
  REQUIRE(t["cases"].size() == 7);
  CHECK(x["machine"]["simgrid_xml"]["hosts"] == 8);
  CHECK(x["machine"]["mpi"] == t["machine"]["mpi"]); // the protocol came back with the file
  CHECK(largest_difference(t, x) <= 1e-9);
  // and the check can fail: without its protocol the same cluster is another machine
  std::string ideal = read_text(xml);
  for (std::size_t at; (at = ideal.find("    <prop id=\"sortlast.mpi.")) != std::string::npos;)
    ideal.erase(at, ideal.find('\n', at) - at + 1);
  const std::string ideal_xml = dir.write("ideal.xml", ideal), ideal_out = dir.file("ideal.json");
  REQUIRE(run(fmt::format("run {} --platform {} --out {} {}", sc, ideal_xml, ideal_out, cache),
              ideal_out + ".log") == 0);
  CHECK(doc_of(ideal_out)["machine"]["mpi"] == "ideal");
  CHECK(largest_difference(t, doc_of(ideal_out)) > 1e-3);
}

TEST_CASE("a hand-written two-cabinet cluster: host order, and its slower uplink shows",
          "[sim][xml-platform]") {
  const TempDir dir("xml-cabinets");
  const std::string cabinets = SORTLAST_SOURCE_DIR "/platforms/xml/two-cabinets.xml";
  // the same 64 nodes in one cabinet: no uplink
  std::string one = read_text(cabinets);
  const std::size_t a = one.find("<cluster id=\"cabinet-b\"");
  const std::size_t b = one.find("</zoneRoute>") + std::string("</zoneRoute>").size();
  REQUIRE(a != std::string::npos);
  one.erase(a, b - a);
  one.replace(one.find("radical=\"0-31\""), 14, "radical=\"0-63\"");
  one.replace(one.find("value=\"../piii-1ghz.toml\""), 25,
              "value=\"" SORTLAST_SOURCE_DIR "/platforms/piii-1ghz.toml\"");
  const std::string single = dir.write("one-cabinet.xml", one);
  auto frame = [&](const std::string& platform, int n) {
    const std::string toml = dir.write(
        fmt::format("s{}.toml", n),
        fmt::format("[scene]\nvolume = \"blobs\"\nsize = [48, 48, 48]\nscreen = [96, 96]\n"
                    "views = 2\n[run]\nn = [{}]\nmethods = [\"BS\", \"BSLMBRC\"]\n",
                    n));
    const std::string out = dir.file(fmt::format("{}-{}.json", n, platform.size()));
    REQUIRE(run(fmt::format("run {} --platform {} --out {} --cache-dir {}", toml, platform, out,
                            dir.file("cache")),
                out + ".log") == 0);
    return doc_of(out);
  };
  const nlohmann::json two64 = frame(cabinets, 64), one64 = frame(single, 64);
  CHECK(two64["machine"]["simgrid_xml"]["first_host"] == "a-0");
  CHECK(two64["machine"]["simgrid_xml"]["last_host"] == "b-31");
  CHECK(two64["machine"]["simgrid_xml"]["hosts"] == 64);
  CHECK(two64["machine"]["mpi"]["eager_threshold_bytes"] == 16384);
  for (std::size_t c = 0; c < 2; ++c) {
    INFO(two64["cases"][c]["method"]);
    // 64 processors: the first round's 32 partner pairs cross the uplink, its headers and then
    // its data, each paying the uplink's 10 us beside what its 125 MB/s shared by 32 flows adds
    const double extra_ms = two64["cases"][c]["breakdown_ms"]["com"].get<double>() -
                            one64["cases"][c]["breakdown_ms"]["com"].get<double>();
    CHECK(extra_ms >= 2 * 0.010 * (1 - 1e-9));
  }
  // 32 processors stay in cabinet a (a-0 .. a-31): the uplink is never used
  CHECK(largest_difference(frame(cabinets, 32), frame(single, 32)) <= 1e-9);
}

TEST_CASE("run.hosts places processors on the hosts it names or matches", "[sim][xml-platform]") {
  const TempDir dir("xml-hosts");
  const std::string cabinets = SORTLAST_SOURCE_DIR "/platforms/xml/two-cabinets.xml";
  auto frame = [&](const std::string& name, const std::string& hosts) {
    return blobs_frame(dir, name, fmt::format("platform = \"{}\"\n{}", cabinets, hosts));
  };
  const nlohmann::json plain = frame("plain", "");
  // the default order, spelled out: the same machine
  const nlohmann::json same =
      frame("same", "[run.hosts]\nnames = [\"a-0\", \"a-1\", \"a-2\", \"a-3\", \"a-4\", \"a-5\", "
                    "\"a-6\", \"a-7\"]\n");
  CHECK(largest_difference(plain, same) <= 1e-12);
  // the other cabinet by a regex: the same switch, so the same frame, on other hosts
  const nlohmann::json b = frame("b", "[run.hosts]\nmatch = \"b-[0-9]+\"\n");
  CHECK(b["machine"]["simgrid_xml"]["first_host"] == "b-0");
  CHECK(b["machine"]["simgrid_xml"]["hosts"] == 32);
  CHECK(largest_difference(plain, b) <= 1e-12);
  // alternating cabinets: every binary-swap round's partners 1, 2, 4 apart cross the uplink in
  // round one (partners 1 apart sit in different cabinets)
  const nlohmann::json split =
      frame("split", "[run.hosts]\nnames = [\"a-0\", \"b-0\", \"a-1\", \"b-1\", \"a-2\", \"b-2\", "
                     "\"a-3\", \"b-3\"]\n");
  CHECK(split["machine"]["simgrid_xml"]["first_host"] == "a-0");
  CHECK(split["machine"]["simgrid_xml"]["last_host"] == "b-3");
  for (std::size_t c = 0; c < 2; ++c) {
    INFO(plain["cases"][c]["method"]);
    CHECK(split["cases"][c]["breakdown_ms"]["com"].get<double>() >
          plain["cases"][c]["breakdown_ms"]["com"].get<double>() + 0.010);
  }
}

TEST_CASE("run.compute = host-speed charges compute at each XML host's speed",
          "[sim][xml-platform]") {
  const TempDir dir("xml-speed");
  // one cluster at twice the calibration host's speed
  const std::string xml = dir.write(
      "fast.xml",
      fmt::format("{}<platform version=\"4.1\"><zone id=\"z\" routing=\"Full\"><prop "
                  "id=\"sortlast.calibration\" value=\"{}/platforms/piii-1ghz.toml\"/><prop "
                  "id=\"sortlast.calibration_host_speed_flops\" value=\"1e9\"/>"
                  "<cluster id=\"c\" prefix=\"c-\" suffix=\"\" radical=\"0-7\" speed=\"2Gf\" "
                  "bw=\"125MBps\" lat=\"50us\" bb_bw=\"2GBps\" bb_lat=\"0us\"/></zone>"
                  "</platform>\n",
                  kDoctype, SORTLAST_SOURCE_DIR));
  auto frame = [&](const std::string& compute) {
    return blobs_frame(dir, compute,
                       fmt::format("platform = \"{}\"\ncompute = \"{}\"\n", xml, compute));
  };
  const nlohmann::json calib = frame("calibration"), fast = frame("host-speed");
  CHECK(calib["machine"]["simgrid_xml"]["compute"] == "calibration");
  CHECK(fast["machine"]["simgrid_xml"]["compute"] == "host-speed");
  for (std::size_t c = 0; c < 2; ++c)
    for (const char* part : {"cpy", "cal"}) {
      INFO(calib["cases"][c]["method"] << " T_" << part);
      const double slow = calib["cases"][c]["breakdown_ms"][part].get<double>();
      CHECK(slow > 0);
      CHECK(fast["cases"][c]["breakdown_ms"][part].get<double>() ==
            Approx(0.5 * slow).epsilon(1e-9));
    }
}

TEST_CASE("XML platforms: a bad file, too few hosts and the rungs that cannot model one",
          "[sim][xml-platform][bad-input]") {
  const TempDir dir("xml-bad");
  const std::string sc = SORTLAST_SOURCE_DIR "/tests/data/table2_reduced.toml";
  const std::string cache = "--cache-dir " + dir.file("cache");
  auto refused = [&](const std::string& args, const std::string& expected) {
    const std::string log = dir.file("refused.log"), out = dir.file("out.json");
    CHECK(run(fmt::format("{} --out {} {}", args, out, cache), log) == 1);
    const std::string text = read_text(log);
    INFO(text);
    CHECK(text.find(expected) != std::string::npos);
    CHECK(std::count(text.begin(), text.end(), '\n') == 1);
    CHECK_FALSE(std::ifstream(out).good()); // nothing written
  };
  const std::string four = dir.write("four.xml", cluster_file(4));
  refused(fmt::format("run {} --platform {}", sc, four), "n = 8 needs 8 nodes, platform four");
  const std::string broken = dir.write(
      "broken.xml", std::string(kDoctype) + "<platform version=\"4.1\"><cluster id=\"c\"\n");
  refused(fmt::format("run {} --platform {}", sc, broken),
          "broken.xml: not a platform SimGrid loads");
  const std::string unknown = dir.write(
      "unknown.xml", std::string(kDoctype) +
                         "<platform version=\"4.1\"><zone id=\"z\" routing=\"Full\">"
                         "<prop id=\"sortlast.eager\" value=\"1\"/><host id=\"h\" speed=\"1Gf\"/>"
                         "</zone></platform>\n");
  refused(fmt::format("run {} --platform {}", sc, unknown), "unknown property sortlast.eager");
  refused(fmt::format("run {} --platform {}", sc, dir.file("missing.xml")), "no such file");
  refused(fmt::format("run {} --platform {} --model ns-3", sc, four), "star topology only");
  // the ladder: the SimGrid rungs run it, the closed form and the dag say why they cannot
  const std::string eight = dir.write("eight.xml", cluster_file(8));
  // a scenario names its XML file as the issue writes it, "mycluster.xml": beside the scenario
  const std::string beside = dir.write(
      "beside.toml", "[scene]\nvolume = \"blobs\"\nsize = [24, 24, 24]\nscreen = [32, 32]\n"
                     "views = 1\n[run]\nn = [8]\nmethods = [\"BS\"]\nplatform = \"eight.xml\"\n");
  const std::string beside_out = dir.file("beside.json");
  REQUIRE(run(fmt::format("run {} --out {} {}", beside, beside_out, cache), beside_out + ".log") ==
          0);
  CHECK(doc_of(beside_out)["machine"]["simgrid_xml"]["file"] == eight);
  const std::string acc = dir.file("accuracy.json");
  REQUIRE(
      run(fmt::format("accuracy {} --platform {} --models analytic,dag,simgrid-CM02 --out {} {}",
                      sc, eight, acc, cache),
          acc + ".log") == 0);
  const nlohmann::json ladder = doc_of(acc);
  std::map<std::string, nlohmann::json> models;
  for (const auto& m : ladder["models"])
    models[m["model"]] = m;
  CHECK_THAT(models["analytic"]["status"].get<std::string>(), Catch::Contains("skipped"));
  CHECK_THAT(models["dag"]["status"].get<std::string>(), Catch::Contains("skipped"));
  CHECK(models["simgrid-CM02"]["cases"].size() == 7);
}

} // namespace xml_platform_test
