// `sortlast sparsity SCENARIO.toml`: the sparsity signature of a scene, measured the same way on
// every scene. Per n, over the views: p (non-blank pixels of the final image), mean P0
// (non-blank pixels per subimage) beside the study's model P0 = p n^(-2/3), mean BR and MBR
// areas, the fraction of blank pixels inside the BR and inside the MBR spans, and the bytes each
// method sends per processor (from the kernels' work counters, per stage and in all), with the
// ratios that carry the study's signal: BSLMBR/BSLBR (MBR), BSLBRC/BSLBR and BSLMBRC/BSLMBR (RLE).
#include "tools/sortlast/commands.hpp"
#include "tools/store/code_version.hpp"

#include "compositing/inprocess.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/study/scene.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

namespace sortlast::cli {

namespace {
struct SparsityOptions {
  std::string scenario;
  std::vector<int> n{2, 4, 8, 16, 32, 64};
  std::vector<std::string> methods; // empty: the scenario's
  std::string preset;               // a transfer-function preset instead of the scenario's
  std::string json;
  bool no_cache = false;
  std::string cache_dir = app::default_cache_directory(); // as every command (README)
};

// What one n measures, summed over views and processors (means are taken at the end).
struct Signature {
  double p0 = 0, br = 0, mbr = 0, nonblank = 0;
  std::map<std::string, double> bytes;                    // per processor, all stages
  std::map<std::string, std::vector<double>> stage_bytes; // per processor, per stage
};

// Runs each method's kernels on the view's subimages and adds the bytes sent per processor.
void add_method_bytes(Signature& sig, const app::RenderedView& rv,
                      const std::vector<std::string>& methods, int n, int views) {
  for (const std::string& name : methods) {
    std::vector<Image> dense;
    for (const SparseSubimage& s : rv.subimages)
      dense.push_back(s.to_dense()); // writes only the spans (images allocate lazily)
    const InProcessResult r = run_in_process(method_by_name(name), std::move(dense), rv.order);
    auto& per_stage = sig.stage_bytes[name];
    for (const ProcessorTrace& t : r.processors) {
      per_stage.resize(t.stages.size(), 0.0);
      for (std::size_t k = 0; k < t.stages.size(); ++k) {
        const double b = double(t.stages[k].bytes_sent()) / (double(n) * views);
        per_stage[k] += b;
        sig.bytes[name] += b;
      }
    }
  }
}

double ratio(const Signature& s, const char* a, const char* b) {
  const auto x = s.bytes.find(a), y = s.bytes.find(b);
  if (x == s.bytes.end() || y == s.bytes.end() || y->second <= 0) return std::nan("");
  return x->second / y->second;
}

// The wall time of the ray casting and the samples it took, over every rendering.
struct RenderCost {
  double seconds = 0, samples = 0;
  void add(const app::RenderedView& rv) {
    seconds += rv.render_wall_s;
    samples += double(rv.stats.samples);
  }
};

// The signature at one n, over the views; `p0` gets each view's mean P0.
Signature measure_n(app::SceneRenderer& renderer, int n, int views,
                    const std::vector<std::string>& methods, std::vector<double>& p0,
                    RenderCost& cost) {
  Signature sig;
  p0.assign(static_cast<std::size_t>(views), 0.0);
  for (int v = 0; v < views; ++v) {
    const app::RenderedView rv = renderer.render(n, v);
    cost.add(rv);
    double sum = 0;
    for (const SparseSubimage& s : rv.subimages) {
      sum += double(s.nonblank());
      sig.br += double(s.br_area()) / (n * views);
      sig.mbr += double(s.mbr_area()) / (n * views);
    }
    p0[static_cast<std::size_t>(v)] = sum / n;
    sig.p0 += sum / n / views;
    add_method_bytes(sig, rv, methods, n, views);
  }
  return sig;
}

// Prints one n's line (and its bytes ratios) and returns its "by_n" row; a method that sent
// nothing (n = 1) is listed with 0 bytes.
nlohmann::json report_n(int n, Signature& sig, const std::vector<double>& p0, double p_mean,
                        const std::vector<std::string>& methods) {
  const double model = p_mean * std::pow(double(n), -2.0 / 3.0);
  const double blank_br = sig.br > 0 ? 1.0 - sig.p0 / sig.br : 0.0;
  const double blank_mbr = sig.mbr > 0 ? 1.0 - sig.p0 / sig.mbr : 0.0;
  std::string kb;
  for (const std::string& m : methods)
    kb += fmt::format(" {} {:.1f}", m, sig.bytes[m] / 1024.0); // 0 (and listed) if none
  fmt::print("{:>5} {:>10.0f} {:>9.0f} {:>6.2f} {:>10.0f} {:>10.0f} {:>8.1f}% {:>8.1f}%  {}\n", n,
             sig.p0, model, sig.p0 / model, sig.br, sig.mbr, 100 * blank_br, 100 * blank_mbr, kb);
  nlohmann::json row{{"n", n},
                     {"nonblank_p0_mean_per_view", p0},
                     {"nonblank_p0_mean", sig.p0},
                     {"p0_model", model},
                     {"br_area_mean", sig.br},
                     {"mbr_area_mean", sig.mbr},
                     {"blank_fraction_in_br", blank_br},
                     {"blank_fraction_in_mbr", blank_mbr},
                     {"bytes_per_proc", sig.bytes},
                     {"bytes_per_proc_per_stage", sig.stage_bytes}};
  const std::pair<const char*, std::pair<const char*, const char*>> ratios[] = {
      {"BSLMBR/BSLBR", {"BSLMBR", "BSLBR"}},
      {"BSLBRC/BSLBR", {"BSLBRC", "BSLBR"}},
      {"BSLMBRC/BSLMBR", {"BSLMBRC", "BSLMBR"}}};
  std::string shown;
  for (const auto& [label, ab] : ratios) {
    const double r = ratio(sig, ab.first, ab.second);
    if (std::isnan(r)) continue;
    row["bytes_ratios"][label] = r;
    shown += fmt::format("  {} {:.3f}", label, r);
  }
  if (!shown.empty()) fmt::print("{:>5} bytes ratios:{}\n", "", shown);
  return row;
}

void run_sparsity(const SparsityOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  app::Scenario sc = app::load_scenario(o.scenario);
  if (!o.preset.empty()) // the same scene through another preset (one signature per preset)
    app::apply_transfer_function_preset(sc.scene, o.preset);
  const std::vector<std::string> methods = o.methods.empty() ? sc.run.methods : o.methods;
  for (int n : o.n) // before the first rendering
    if (const std::string refusal = app::frame_refusal(sc.scene, n); !refusal.empty())
      throw CLI::ValidationError("--n", refusal);
  app::SceneRenderer renderer(sc.scene, {!o.no_cache, o.cache_dir});
  const int views = sc.scene.sweep.views;
  nlohmann::json j;
  j["scenario"] = sc.path;
  j["code_version"] = app::code_version();
  j["volume"] = sc.scene.volume;
  j["transfer_function_preset"] = sc.scene.tf_preset;
  j["screen"] = {sc.scene.width, sc.scene.height};
  j["views"] = views;
  j["methods"] = methods;
  std::vector<double> p(static_cast<std::size_t>(views));
  RenderCost cost;
  for (int v = 0; v < views; ++v) {
    const app::RenderedView whole = renderer.render(1, v);
    p[static_cast<std::size_t>(v)] = double(whole.subimages[0].nonblank());
    cost.add(whole);
  }
  j["nonblank_final_per_view"] = p;
  double p_mean = 0;
  for (double x : p)
    p_mean += x / views;
  fmt::print("{}: {} x {} screen, {} views; p = non-blank pixels of the final image ({:.0f})\n",
             sc.scene.volume, sc.scene.width, sc.scene.height, views, p_mean);
  fmt::print("{:>5} {:>10} {:>9} {:>6} {:>10} {:>10} {:>9} {:>9}   KB sent per processor\n", "n",
             "mean P0", "p n^-2/3", "ratio", "mean BR", "mean MBR", "blank BR", "blank MBR");
  for (int n : o.n) {
    std::vector<double> p0;
    Signature sig = measure_n(renderer, n, views, methods, p0, cost);
    j["by_n"].push_back(report_n(n, sig, p0, p_mean, methods));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j["wall_s"] = wall;
  if (!o.json.empty())
    app::write_atomically(o.json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  fmt::print("wall {:.1f} s (ray casting {:.1f} s, {:.0f} M samples; the rest kernels, cache reads "
             "and volume build)\n",
             wall, cost.seconds, cost.samples / 1e6);
}
} // namespace

void register_sparsity(CLI::App& app) {
  auto opts = std::make_shared<SparsityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sparsity", "Sparsity signature per n: p, P0, BR/MBR areas, blank fractions inside them, "
                  "bytes each method sends");
  cmd->add_option("scenario", opts->scenario, "scenario file (TOML)")->required();
  cmd->add_option("--n", opts->n, "processor counts")
      ->delimiter(',')
      ->check(CLI::Range(1, 4096))
      ->check(power_of_two())
      ->capture_default_str();
  cmd->add_option("--methods", opts->methods,
                  "methods whose bytes to count (default: the "
                  "scenario's)")
      ->delimiter(',')
      ->check(method_name());
  cmd->add_option("--transfer-function", opts->preset,
                  "a transfer-function preset instead of the scenario's")
      ->check(CLI::IsMember(transfer_function_preset_names()));
  cmd->add_option("--json", opts->json, "write the signature as JSON");
  cmd->add_flag("--no-cache", opts->no_cache,
                "render even if cached subimages exist, and do not store them");
  cmd->add_option("--cache-dir", opts->cache_dir, "subimage cache directory")
      ->capture_default_str();
  cmd->callback([opts] { run_sparsity(*opts); });
}

} // namespace sortlast::cli
