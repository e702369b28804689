// Small end-to-end runs of the program: `sortlast sparsity` on a doughnut (a hole inside its
// bounding rectangle, which MBR skips) and a box seen face on (a filled rectangle: nothing to
// skip); `sortlast run` and `sortlast accuracy` at n = 1 and n = 2.
#include "compositing/method.hpp"
#include "tests/support/naive_packer.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sys/wait.h>

using sortlast::testing::TempDir;

namespace {
nlohmann::json signature(const TempDir& dir, const std::string& name, const std::string& scene) {
  const std::string toml = dir.write(name + ".toml", scene);
  const std::string out = dir.file(name + ".json");
  const std::string cmd = fmt::format("{} sparsity {} --n 8 --json {} --cache-dir {} > {}.log 2>&1",
                                      SORTLAST_PROGRAM, toml, out, dir.file("cache"), out);
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  REQUIRE(j["by_n"].size() == 1);
  return j["by_n"][0];
}
} // namespace

TEST_CASE("sparsity signature: blank pixels inside BR and MBR, and the bytes they cost",
          "[sparsity]") {
  const TempDir dir("sparsity-cli");
  const auto torus =
      signature(dir, "torus",
                "[scene]\nvolume = \"torus\"\nsize = [48, 48, 48]\nscreen = [64, 64]\n"
                "views = 2\nelevation_deg = 60.0\n[run]\nn = [8]\n");
  const auto box = signature(dir, "box",
                             "[scene]\nvolume = \"dense\"\nsize = [32, 32, 32]\nscreen = [64, 64]\n"
                             "views = 1\n[run]\nn = [8]\n");
  const double p0 = torus["nonblank_p0_mean"], br = torus["br_area_mean"],
               mbr = torus["mbr_area_mean"];
  INFO(torus.dump(1));
  REQUIRE(p0 > 0);
  REQUIRE(br >= mbr);
  REQUIRE(mbr >= p0);
  REQUIRE(torus["blank_fraction_in_br"].get<double>() == Approx(1 - p0 / br));
  REQUIRE(torus["blank_fraction_in_br"].get<double>() > 0.2); // the hole seen from above
  REQUIRE(torus["blank_fraction_in_mbr"].get<double>() <
          torus["blank_fraction_in_br"].get<double>());
  REQUIRE(torus["bytes_ratios"]["BSLMBR/BSLBR"].get<double>() < 0.95); // MBR skips the hole
  // every method's bytes per processor and stage, over the views, against the naive packer on
  // the same subimages (rendered into the command's cache)
  {
    const sortlast::app::Scenario sc = sortlast::app::load_scenario(dir.file("torus.toml"));
    sortlast::app::SceneRenderer renderer(sc.scene, {true, dir.file("cache")});
    std::vector<std::vector<sortlast::Image>> views;
    for (int v = 0; v < 2; ++v) {
      views.emplace_back();
      for (const auto& s : renderer.render(8, v).subimages)
        views.back().push_back(s.to_dense());
    }
    REQUIRE(torus["bytes_per_proc_per_stage"].size() >= 7);
    for (const auto& [name, per_stage] : torus["bytes_per_proc_per_stage"].items()) {
      const sortlast::Method m = sortlast::method_by_name(name);
      if (m.codec != sortlast::Codec::None && m.codec != sortlast::Codec::Rle) continue;
      INFO(name);
      REQUIRE(per_stage.size() == 3); // log2 8 stages
      double total = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        double want = 0;
        for (const auto& scene : views) {
          const auto p = sortlast::naive::pack_binary_swap(m, scene);
          for (const auto& rounds : p.sent)
            want += double(rounds[k].header + rounds[k].payload) / (8 * 2);
        }
        REQUIRE(per_stage[k].get<double>() == Approx(want).epsilon(1e-12));
        total += want;
      }
      REQUIRE(torus["bytes_per_proc"][name].get<double>() == Approx(total).epsilon(1e-12));
    }
  }
  // a box seen face on fills its rectangles: nothing blank inside, MBR sends what BR sends
  INFO(box.dump(1));
  REQUIRE(box["blank_fraction_in_br"].get<double>() == 0.0);
  REQUIRE(box["blank_fraction_in_mbr"].get<double>() == 0.0);
  REQUIRE(box["bytes_ratios"]["BSLMBR/BSLBR"].get<double>() == Approx(1.0).epsilon(0.02));
}

TEST_CASE("n = 1 and n = 2 through sortlast run and sortlast accuracy", "[sim]") {
  const TempDir dir("n12-cli");
  const std::string toml =
      dir.write("n12.toml", "[scene]\nvolume = \"blobs\"\nsize = [32, 32, 32]\nscreen = [48, 48]\n"
                            "views = 2\n[run]\nn = [1, 2]\nmethods = [\"BS\", \"BSLMBRC\"]\n");
  const std::string run =
      fmt::format("{} run {} --out {} --cache-dir {} > {} 2>&1", SORTLAST_PROGRAM, toml,
                  dir.file("run.json"), dir.file("cache"), dir.file("run.log"));
  REQUIRE(std::system(run.c_str()) == 0);
  const std::string acc = fmt::format(
      "{} accuracy {} --models analytic,dag,simgrid-CM02 --fig11-n 2 --out {} "
      "--cache-dir {} > {} 2>&1",
      SORTLAST_PROGRAM, toml, dir.file("acc.json"), dir.file("cache"), dir.file("acc.log"));
  REQUIRE(std::system(acc.c_str()) == 0);
  std::ifstream rin(dir.file("run.json")), ain(dir.file("acc.json"));
  const auto r = nlohmann::json::parse(rin), a = nlohmann::json::parse(ain);
  for (const auto& c : r["cases"]) {
    INFO(c.dump());
    if (c["n"] == 1) {
      REQUIRE(c["breakdown_ms"]["all"].get<double>() == 0.0); // nothing to composite
      REQUIRE(c["image_max_abs_error"].get<double>() == 0.0); // the subimage is the image
    } else {
      REQUIRE(c["breakdown_ms"]["all"].get<double>() > 0.0);
    }
  }
  for (const auto& m : a["models"])
    for (const auto& c : m["cases"])
      if (c["n"] == 1) {
        INFO(m["model"] << " " << c.dump());
        REQUIRE(c["breakdown_ms"]["all"].get<double>() == 0.0);
        REQUIRE(c["error_vs_reference"].get<double>() == 0.0); // exact, not undefined
      }
}

TEST_CASE("timeline: each processor's intervals tile [0, T_all] and add up to its breakdown",
          "[timeline]") {
  const TempDir dir("timeline-cli");
  const std::string toml =
      dir.write("t.toml", "[scene]\nvolume = \"blobs\"\nsize = [40, 40, 40]\nscreen = [48, 48]\n"
                          "views = 2\n[run]\nn = [8]\n");
  for (const char* method : {"BS", "BSLMBRC", "directsend-MBR-RLE", "23swap-BR-raw"}) {
    INFO(method);
    const int n = std::string(method).rfind("23swap", 0) == 0 ? 6 : 8;
    const std::string tl = dir.file(fmt::format("{}.json", method)),
                      cs = dir.file(fmt::format("{}.case.json", method));
    const std::string cache = dir.file("cache");
    REQUIRE(std::system(fmt::format("{} timeline {} --n {} --method {} --view 1 --json {} "
                                    "--cache-dir {} > {}.log 2>&1",
                                    SORTLAST_PROGRAM, toml, n, method, tl, cache, tl)
                            .c_str()) == 0);
    REQUIRE(std::system(fmt::format("{} case {} --n {} --method {} --view 1 --out {} "
                                    "--cache-dir {} > {}.log 2>&1",
                                    SORTLAST_PROGRAM, toml, n, method, cs, cache, cs)
                            .c_str()) == 0);
    std::ifstream a(tl), b(cs);
    const nlohmann::json t = nlohmann::json::parse(a), c = nlohmann::json::parse(b);
    REQUIRE(t["processors"].size() == static_cast<std::size_t>(n));
    for (std::size_t r = 0; r < t["processors"].size(); ++r) {
      double at = 0;
      std::map<std::string, double> sum;
      for (const auto& i : t["processors"][r]["intervals"]) {
        REQUIRE(i["begin_ms"].get<double>() == at); // no gap, no overlap
        at = i["end_ms"].get<double>();
        sum[i["phase"].get<std::string>()] += at - i["begin_ms"].get<double>();
      }
      REQUIRE(at == t["t_all_ms"].get<double>());
      const auto& bd = c["breakdown_ms_per_proc"][r];
      REQUIRE(sum["copy"] == Approx(bd["cpy"].get<double>()).margin(1e-9));
      REQUIRE(sum["wait"] == Approx(bd["syn"].get<double>()).margin(1e-9));
      REQUIRE(sum["transfer"] == Approx(bd["com"].get<double>()).margin(1e-9));
      REQUIRE(sum["composite"] == Approx(bd["cal"].get<double>()).margin(1e-9));
      REQUIRE(sum["finish"] == Approx(bd["fin"].get<double>()).margin(1e-9));
    }
  }
}

TEST_CASE("timeline: an n the method's schedule does not allow is one line naming both, exit 1",
          "[timeline][bad-input]") {
  const TempDir dir("timeline-bad-n");
  const std::string toml = dir.write(
      "t.toml", "[scene]\nvolume = \"blobs\"\nsize = [16, 16, 16]\nscreen = [16, 16]\nviews = 1\n");
  const std::string err = dir.file("err.txt");
  const int status =
      std::system(fmt::format("{} timeline {} --n 12 --method BS --json {} --cache-dir {} 2> {}",
                              SORTLAST_PROGRAM, toml, dir.file("t.json"), dir.file("c"), err)
                      .c_str());
  REQUIRE(WEXITSTATUS(status) == 1);
  std::ifstream in(err);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(text.find("method BS, n = 12: binary swap needs n = 2^s") != std::string::npos);
  REQUIRE(std::count(text.begin(), text.end(), '\n') == 1);
  REQUIRE_FALSE(std::ifstream(dir.file("t.json")).good()); // nothing written
}

TEST_CASE("noise seeds through sortlast run: mean and spread per case, and off by default",
          "[sim][noise]") {
  const TempDir dir("seeds-cli");
  // the shipped Myrinet platform with jitter added, so that every seed draws differently
  std::ifstream shipped(SORTLAST_SOURCE_DIR "/platforms/myrinet2000.toml");
  std::string platform((std::istreambuf_iterator<char>(shipped)), std::istreambuf_iterator<char>());
  platform.replace(platform.find("compute_jitter = 0.0"), 20, "compute_jitter = 0.2");
  platform.replace(platform.find("calibration = \"piii-1ghz.toml\""), 30,
                   "calibration = \"" SORTLAST_SOURCE_DIR "/platforms/piii-1ghz.toml\"");
  const std::string file = dir.write("noisy.toml", platform);
  auto run = [&](const std::string& name, const std::string& run_table) {
    const std::string toml = dir.write(
        name + ".toml", "[scene]\nvolume = \"blobs\"\nsize = [32, 32, 32]\nscreen = [48, 48]\n"
                        "views = 2\n[run]\nn = [4]\nmethods = [\"BSLMBRC\"]\nplatform = \"" +
                            file + "\"\n" + run_table);
    const std::string cmd =
        fmt::format("{} run {} --out {} --cache-dir {} > {} 2>&1", SORTLAST_PROGRAM, toml,
                    dir.file(name + ".json"), dir.file("cache"), dir.file(name + ".log"));
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(dir.file(name + ".json"));
    return nlohmann::json::parse(in)["cases"][0];
  };
  const auto off = run("off", "seeds = 3\n"); // noise off: one draw is all there is
  CHECK(off["seeds"] == 1);
  CHECK(off["noise"] == "off");
  CHECK(off["breakdown_ms_std"]["all"].get<double>() == 0.0);
  const auto on = run("on", "noise = \"on\"\nseeds = 3\n");
  INFO(on.dump());
  CHECK(on["seeds"] == 3);
  CHECK(on["breakdown_ms_std"]["cpy"].get<double>() > 0.0);
  CHECK(on["breakdown_ms_std"]["all"].get<double>() > 0.0);
  // jitter only delays: the mean over seeds is slower than the noise-free run
  CHECK(on["breakdown_ms"]["all"].get<double>() > off["breakdown_ms"]["all"].get<double>());
  const auto again = run("again", "noise = \"on\"\nseeds = 3\n");
  CHECK(again["breakdown_ms"] == on["breakdown_ms"]);
  CHECK(again["breakdown_ms_std"] == on["breakdown_ms_std"]);
}

TEST_CASE("timeline --paje: SimGrid's trace holds every processor's states", "[sim][timeline]") {
  const TempDir dir("paje-cli");
  const std::string toml =
      dir.write("p.toml", "[scene]\nvolume = \"blobs\"\nsize = [32, 32, 32]\nscreen = [48, 48]\n"
                          "views = 1\n[run]\nn = [4]\n");
  const std::string trace = dir.file("case.trace");
  const std::string cmd = fmt::format(
      "{} timeline {} --n 4 --method BSLMBRC --json {} --paje {} --cache-dir {} > {} 2>&1",
      SORTLAST_PROGRAM, toml, dir.file("t.json"), trace, dir.file("cache"), dir.file("t.log"));
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(trace);
  REQUIRE(in.good());
  std::map<std::string, int> events; // Paje event id -> count
  std::set<std::string> actors;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '%' || line[0] == '#') continue;
    const std::string id = line.substr(0, line.find(' '));
    ++events[id];
    for (int r = 0; r < 4; ++r)
      if (line.rfind("6 ", 0) == 0 && line.find(fmt::format("\"p{}-", r)) != std::string::npos)
        actors.insert(std::to_string(r));
  }
  CHECK(actors.size() == 4); // one container per processor
  // states pushed and popped in pairs (PajePushState 12, PajePopState 13), and some of them
  CHECK(events["12"] > 4 * 2);
  CHECK(events["12"] == events["13"]);
}
