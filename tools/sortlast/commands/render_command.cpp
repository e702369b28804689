// `sortlast render SCENARIO.toml`: render one view of a scenario's scene for n processors,
// composite the subimages with the serial reference, and report the scene's sparsity.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/machine_options.hpp"
#include "tools/store/code_version.hpp"

#include "compositing/reference.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/store/png_writer.hpp"
#include "tools/study/scene.hpp"

#include <chrono>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>

namespace sortlast::cli {

namespace {
struct RenderOptions {
  std::string scenario;
  int n = 0; // 0: the scenario's first n
  int view = 0;
  std::string png, json;
  bool no_cache = false;
  std::string cache_dir = app::default_cache_directory(); // as every command (README)
  app::SceneOverrides scene;
};

void run_render(const RenderOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  app::Scenario sc = app::load_scenario(o.scenario);
  app::apply_scene_overrides(sc, o.scene);
  const int n = o.n > 0 ? o.n : sc.run.n.front();
  if (const std::string refusal = app::frame_refusal(sc.scene, n); !refusal.empty())
    throw CLI::ValidationError("--n", refusal);
  if (o.view >= sc.scene.sweep.views)
    throw app::ScenarioError(fmt::format("--view {}: the scenario {} has views 0..{}", o.view,
                                         o.scenario, sc.scene.sweep.views - 1));
  app::SceneRenderer renderer(sc.scene, {!o.no_cache, o.cache_dir});
  const app::RenderedView rv = renderer.render(n, o.view);
  // streaming over the sparse subimages: n dense screens would not fit (n = 1024 at 2048^2)
  const Image final_image =
      composite_reference(rv.subimages, rv.order.front_to_back(CompositingTree::standard(n)));
  const app::RenderedView whole = renderer.render(1, o.view);
  const double error = max_abs_difference(final_image, whole.subimages[0].to_dense());

  nlohmann::json j;
  j["scenario"] = sc.path;
  j["code_version"] = app::code_version();
  j["volume"] = sc.scene.volume;
  j["n"] = n;
  j["view"] = o.view;
  j["screen"] = {sc.scene.width, sc.scene.height};
  j["nonblank_final"] = final_image.count_nonblank();
  std::vector<std::uint64_t> nonblank;
  std::vector<std::int64_t> br, mbr;
  double p0 = 0;
  for (const SparseSubimage& s : rv.subimages) {
    nonblank.push_back(s.nonblank());
    br.push_back(s.br_area());
    mbr.push_back(s.mbr_area());
    p0 += double(s.nonblank()) / n;
  }
  j["nonblank_per_proc"] = nonblank;
  j["br_area_per_proc"] = br;
  j["mbr_area_per_proc"] = mbr;
  j["composite_vs_full_max_abs_error"] = error;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["wall_s"] = wall;

  if (!o.png.empty()) app::write_png(o.png, final_image, sc.scene.background);
  if (!o.json.empty())
    app::write_atomically(o.json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });

  fmt::print("{} view {}/{} n {}: p = {} non-blank pixels of {} x {}, mean P0 = {:.0f}\n",
             sc.scene.volume, o.view, sc.scene.sweep.views, n,
             j["nonblank_final"].get<std::uint64_t>(), sc.scene.width, sc.scene.height, p0);
  fmt::print("composite vs whole-volume render: max abs error {:.2e}\n", error);
  if (rv.cache_hit)
    fmt::print("subimages from cache {}\n", rv.cache_file);
  else
    fmt::print("volume built in {:.2f} s; rendered in {:.2f} s: {} rays, {} samples ({:.1f} M "
               "samples/s)\n",
               rv.volume_wall_s, rv.render_wall_s, rv.stats.rays, rv.stats.samples,
               rv.stats.samples / std::max(1e-9, rv.render_wall_s) / 1e6);
  fmt::print("wall {:.2f} s\n", wall);
}
} // namespace

void register_render(CLI::App& app) {
  auto opts = std::make_shared<RenderOptions>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render one view of a scenario's scene and report its sparsity");
  cmd->add_option("scenario", opts->scenario, "scenario file (TOML)")->required();
  add_scene_options(cmd, opts->scene);
  cmd->add_option("--n", opts->n, "processors (overrides the scenario)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--view", opts->view, "view index in the sweep")->check(view_index());
  cmd->add_option("--png", opts->png, "write the composited image as PNG");
  cmd->add_option("--json", opts->json, "write the sparsity report as JSON");
  cmd->add_flag("--no-cache", opts->no_cache,
                "render even if cached subimages exist, and do not store them");
  cmd->add_option("--cache-dir", opts->cache_dir, "subimage cache directory")
      ->capture_default_str();
  cmd->callback([opts] { run_render(*opts); });
}

} // namespace sortlast::cli
