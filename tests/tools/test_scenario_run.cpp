// End to end: `sortlast run` on a reduced Table 2 scenario, checking the breakdown's
// invariants, the image, the traffic, and that a replay from the work traces is identical.
#include "compositing/method.hpp"
#include "compositing/reference.hpp"
#include "tests/support/naive_packer.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <png.h>
#include <set>
#include <simgrid/config.h> // SIMGRID_HAVE_NS3: whether the ns-3 rung can run at all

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

// Per round, the bytes the naive packer finds each processor sends, from the scenario's
// subimages as rendered into `cache`: [view][processor][round - 1].
std::vector<std::vector<std::vector<double>>> naive_bytes(const std::string& method, int n,
                                                          const std::string& cache) {
  const sortlast::app::Scenario sc = sortlast::app::load_scenario(
      std::string(SORTLAST_SOURCE_DIR) + "/tests/data/table2_reduced.toml");
  sortlast::app::SceneRenderer renderer(sc.scene, {true, cache});
  std::vector<std::vector<std::vector<double>>> out;
  for (int v = 0; v < sc.scene.sweep.views; ++v) {
    std::vector<sortlast::Image> dense;
    for (const auto& s : renderer.render(n, v).subimages)
      dense.push_back(s.to_dense());
    const auto p = sortlast::naive::pack_binary_swap(sortlast::method_by_name(method), dense);
    std::vector<std::vector<double>> per_proc;
    for (const auto& rounds : p.sent) {
      per_proc.emplace_back();
      for (const auto& m : rounds)
        per_proc.back().push_back(double(m.header + m.payload));
    }
    out.push_back(per_proc);
  }
  return out;
}

// The pixels of a PNG file, decoded by libpng as 8-bit RGB.
std::vector<png_byte> decode_png(const std::string& path, png_uint_32& w, png_uint_32& h) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&img, path.c_str()) != 0);
  img.format = PNG_FORMAT_RGB;
  std::vector<png_byte> rgb(PNG_IMAGE_SIZE(img));
  REQUIRE(png_image_finish_read(&img, nullptr, rgb.data(), 0, nullptr) != 0);
  w = img.width;
  h = img.height;
  return rgb;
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
    // the bytes per round against the naive packer on the same subimages: per view the mean
    // and the largest over the processors, averaged over the views
    REQUIRE(c["stages"].size() == 3);
    const auto naive = naive_bytes(m, 8, dir + "/cache");
    for (std::size_t k = 0; k < 3; ++k) {
      double mean = 0, max = 0;
      for (const auto& view : naive) {
        double view_max = 0;
        for (const auto& proc : view) {
          mean += proc[k] / double(view.size() * naive.size());
          view_max = std::max(view_max, proc[k]);
        }
        max += view_max / double(naive.size());
      }
      INFO("round " << k + 1);
      REQUIRE(c["stages"][k]["bytes_mean"].get<double>() == Approx(mean).epsilon(1e-12));
      REQUIRE(c["stages"][k]["bytes_max"].get<double>() == Approx(max).epsilon(1e-12));
    }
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
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const double command_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(out);
  const nlohmann::json a = nlohmann::json::parse(in);
  std::map<std::string, nlohmann::json> models;
  for (const auto& m : a["models"])
    models[m["model"]] = m;
  // each model's wall time is a share of the command's own (the ladder runs them one after
  // another, after a warm-up): positive, and together no more than the whole
  double walls = 0;
  for (const char* m :
       {"analytic-p0model", "analytic", "dag", "simgrid-CM02", "simgrid-LV08", "simgrid-SMPI"}) {
    INFO(m);
    REQUIRE(models.count(m) == 1);
    REQUIRE(models[m]["cases"].size() == 7);
    REQUIRE(models[m]["wall_s"].get<double>() > 0);
    walls += models[m]["wall_s"].get<double>();
    for (const auto& c : models[m]["cases"])
      REQUIRE(std::isfinite(c["error_vs_reference"].get<double>()));
  }
  walls += models["ns3"]["wall_s"].get<double>();
  REQUIRE(walls <= command_s);
  // ns-3: this SimGrid was built with it or not (its config.h says which), so the test knows
  // what to expect: a number for every case with its credibility against CM02 judged from the
  // ratio (recomputed here), or a failure that gives its reason and no number
  const nlohmann::json& ns3 = models["ns3"];
  const std::string ns3_status = ns3.value("status", std::string());
  INFO("ns3: " << ns3.dump());
#if SIMGRID_HAVE_NS3
  REQUIRE(ns3["cases"].size() == 7);
  double worst = 1;
  for (std::size_t i = 0; i < 7; ++i) {
    const double a = ns3["cases"][i]["breakdown_ms"]["all"].get<double>(),
                 b = models["simgrid-CM02"]["cases"][i]["breakdown_ms"]["all"].get<double>();
    REQUIRE(std::isfinite(a));
    REQUIRE(a > 0);
    worst = std::max(worst, std::max(a / b, b / a));
  }
  REQUIRE(ns3["ratio_to_cm02_worst"].get<double>() == Approx(worst).epsilon(1e-12));
  REQUIRE(ns3["credible"].get<bool>() == (worst <= 3.0));
  if (worst > 3.0)
    REQUIRE(ns3_status.rfind("NOT CREDIBLE: up to", 0) == 0);
  else
    REQUIRE(ns3_status.empty());
#else
  REQUIRE(ns3["cases"].empty());
  REQUIRE(ns3_status.rfind("failed: ", 0) == 0);
  REQUIRE(ns3_status.size() > std::string("failed: ").size()); // with its reason
  REQUIRE_FALSE(ns3.contains("credible"));
#endif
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
  // the figures decode, and hold a drawing: curves in several colours on the canvas
  for (const char* fig : {"/acc.png", "/fig11.png"}) {
    INFO(fig);
    png_uint_32 w = 0, h = 0;
    const std::vector<png_byte> rgb = decode_png(dir + fig, w, h);
    REQUIRE(w >= 200);
    REQUIRE(h >= 150);
    std::set<std::uint32_t> colours;
    std::size_t inked = 0;
    for (std::size_t i = 0; i < std::size_t{w} * h; ++i) {
      const std::uint32_t c =
          std::uint32_t{rgb[3 * i]} << 16 | std::uint32_t{rgb[3 * i + 1]} << 8 | rgb[3 * i + 2];
      colours.insert(c);
      inked += c != 0xFFFFFF;
    }
    REQUIRE(inked > std::size_t{w} * h / 100);
    REQUIRE(colours.size() >= 8);
  }
}
