// `sortlast sparsity SCENARIO.toml`: per view and per n, the final image's non-blank pixels p
// and the mean non-blank pixels per subimage P0, beside the study's model P0 = p n^(-2/3).
#include "commands.hpp"

#include "app/atomic_file.hpp"
#include "app/scene.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>

namespace sortlast::cli {

namespace {
struct SparsityOptions {
  std::string scenario;
  std::vector<int> n{2, 4, 8, 16, 32, 64};
  std::string json;
  bool no_cache = false;
  std::string cache_dir = ".cache/sortlast";
};

void run_sparsity(const SparsityOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const app::Scenario sc = app::load_scenario(o.scenario);
  app::SceneRenderer renderer(sc.scene, {!o.no_cache, o.cache_dir});
  const int views = sc.scene.sweep.views;
  nlohmann::json j;
  j["scenario"] = sc.path;
  j["code_version"] = SORTLAST_GIT;
  j["volume"] = sc.scene.volume;
  j["screen"] = {sc.scene.width, sc.scene.height};
  std::vector<double> p(static_cast<std::size_t>(views));
  double render_s = 0, samples = 0;
  for (int v = 0; v < views; ++v) {
    const app::RenderedView whole = renderer.render(1, v);
    p[static_cast<std::size_t>(v)] = double(whole.subimages[0].nonblank());
    render_s += whole.render_wall_s;
    samples += double(whole.stats.samples);
  }
  j["nonblank_final_per_view"] = p;
  fmt::print("{}: {} x {} screen, {} views; p = non-blank pixels of the final image\n",
             sc.scene.volume, sc.scene.width, sc.scene.height, views);
  fmt::print("{:>5} {:>10} {:>12} {:>12} {:>8} {:>12} {:>12}\n", "n", "mean p", "mean P0",
             "p n^-2/3", "ratio", "mean BR", "mean MBR");
  double p_mean = 0;
  for (double x : p)
    p_mean += x / views;
  for (int n : o.n) {
    std::vector<double> p0(static_cast<std::size_t>(views));
    double br = 0, mbr = 0;
    for (int v = 0; v < views; ++v) {
      const app::RenderedView rv = renderer.render(n, v);
      render_s += rv.render_wall_s;
      samples += double(rv.stats.samples);
      double sum = 0;
      for (const SparseSubimage& s : rv.subimages) {
        sum += double(s.nonblank());
        br += double(s.br_area()) / (n * views);
        mbr += double(s.mbr_area()) / (n * views);
      }
      p0[static_cast<std::size_t>(v)] = sum / n;
    }
    double p0_mean = 0;
    for (double x : p0)
      p0_mean += x / views;
    const double model = p_mean * std::pow(double(n), -2.0 / 3.0);
    fmt::print("{:>5} {:>10.0f} {:>12.0f} {:>12.0f} {:>8.2f} {:>12.0f} {:>12.0f}\n", n, p_mean,
               p0_mean, model, p0_mean / model, br, mbr);
    j["by_n"].push_back({{"n", n},
                         {"nonblank_p0_mean_per_view", p0},
                         {"nonblank_p0_mean", p0_mean},
                         {"p0_model", model},
                         {"br_area_mean", br},
                         {"mbr_area_mean", mbr}});
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["wall_s"] = wall;
  if (!o.json.empty())
    app::write_atomically(o.json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  fmt::print("wall {:.1f} s (ray casting {:.1f} s, {:.0f} M samples; the rest cache reads and "
             "volume build)\n",
             wall, render_s, samples / 1e6);
}
} // namespace

void register_sparsity(CLI::App& app) {
  auto opts = std::make_shared<SparsityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sparsity",
      "Non-blank pixels of the final image (p) and per subimage (P0) for each view and n");
  cmd->add_option("scenario", opts->scenario, "scenario file (TOML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--n", opts->n, "processor counts")
      ->delimiter(',')
      ->check(CLI::Range(1, 4096))
      ->check(power_of_two())
      ->capture_default_str();
  cmd->add_option("--json", opts->json, "write the table as JSON");
  cmd->add_flag("--no-cache", opts->no_cache,
                "render even if cached subimages exist, and do not store them");
  cmd->add_option("--cache-dir", opts->cache_dir, "subimage cache directory")
      ->capture_default_str();
  cmd->callback([opts] { run_sparsity(*opts); });
}

} // namespace sortlast::cli
