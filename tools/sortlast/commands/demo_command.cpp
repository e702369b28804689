// `sortlast demo`: the seven methods on a synthetic scene, composited in process (no network),
// checked against the serial reference. Shows what each method sends and computes.
#include "tools/sortlast/commands.hpp"

#include "compositing/inprocess.hpp"
#include "compositing/memory_estimate.hpp"
#include "compositing/reference.hpp"
#include "compositing/synthetic.hpp"

#include <fmt/format.h>
#include <memory>

namespace sortlast::cli {

namespace {
struct DemoOptions {
  int n = 8;
  int width = 256;
  int height = 256;
  std::uint64_t seed = 1;
};

struct MethodSummary {
  double mean_bytes_sent = 0, max_bytes_sent = 0, mean_composited = 0, mean_copied = 0;
  double error = 0;
};

MethodSummary summarise(const InProcessResult& r, const ImageD& reference) {
  MethodSummary s;
  for (const ProcessorTrace& p : r.processors) {
    double bytes = 0;
    for (const StageRecord& st : p.stages) {
      bytes += static_cast<double>(st.bytes_sent());
      s.mean_composited += static_cast<double>(st.absorb.composited);
      s.mean_copied += static_cast<double>(st.pack.copied);
    }
    s.mean_bytes_sent += bytes;
    s.max_bytes_sent = std::max(s.max_bytes_sent, bytes);
  }
  const double n = static_cast<double>(r.processors.size());
  s.mean_bytes_sent /= n;
  s.mean_composited /= n;
  s.mean_copied /= n;
  s.error = max_abs_difference(r.final_image, reference);
  return s;
}

void run_demo(const DemoOptions& o) {
  const std::vector<Image> scene = random_blob_scene(o.width, o.height, o.n, o.seed);
  const VisibilityOrder order = VisibilityOrder::uniform(binary_swap_stages(o.n), true);
  const ImageD reference = composite_reference_double(scene, order.front_to_back(o.n));
  std::size_t nonblank_p0 = 0;
  for (const Image& im : scene)
    nonblank_p0 += im.count_nonblank();

  fmt::print(
      "sortlast demo: {} random-blob subimages of {} x {}, seed {}, in process (no network)\n", o.n,
      o.width, o.height, o.seed);
  fmt::print("mean non-blank pixels per subimage (P0): {:.0f}\n\n",
             static_cast<double>(nonblank_p0) / o.n);
  fmt::print("{:<8} {:>17} {:>11} {:>12} {:>12} {:>10} {:>10}\n", "method", "schedule",
             "rect+codec", "KB sent/proc", "max KB/proc", "copied/p", "compos./p");
  for (const Method& m : all_methods()) {
    const MethodSummary s = summarise(run_in_process(m, scene, order), reference);
    fmt::print("{:<8} {:>17} {:>11} {:>12.1f} {:>12.1f} {:>10.0f} {:>10.0f}   max |err| {:.2e}\n",
               m.name, m.schedule, fmt::format("{}+{}", to_string(m.rect), to_string(m.codec)),
               s.mean_bytes_sent / 1024.0, s.max_bytes_sent / 1024.0, s.mean_copied,
               s.mean_composited, s.error);
  }
  fmt::print("\nerror bound for {} layers (binary swap, 1.5 d (d + 1) u): {:.2e}\n", o.n,
             tree_composite_bound(o.n).max_abs());
}
} // namespace

void register_demo(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Run the seven methods in process on a synthetic scene and print their work");
  cmd->add_option("--n", opts->n, "processors (a power of two)")
      ->check(CLI::Range(1, 4096))
      ->check(power_of_two());
  cmd->add_option("--width", opts->width, "screen width")->check(CLI::Range(1, kMaxImageSide));
  cmd->add_option("--height", opts->height, "screen height")->check(CLI::Range(1, kMaxImageSide));
  cmd->add_option("--seed", opts->seed, "scene seed");
  cmd->callback([opts] {
    // the demo's subimages are dense screens (random blobs anywhere), plus the reference in
    // double precision: refused before they are allocated when the machine cannot hold them
    const auto w = std::uint64_t(opts->width), h = std::uint64_t(opts->height);
    const auto bytes = checked_product({w, h, 16, std::uint64_t(opts->n) + 2});
    const std::string refusal = memory_refusal(bytes, " of subimages");
    if (!refusal.empty())
      throw CLI::ValidationError("--n", fmt::format("screen {} x {} at n = {} {}", opts->width,
                                                    opts->height, opts->n, refusal));
    run_demo(*opts);
  });
}

} // namespace sortlast::cli
