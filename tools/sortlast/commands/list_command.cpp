// `sortlast list`: what the program knows, by kind (methods, schedules, codecs, platforms,
// topologies, network models, volumes, transfer-function presets, sweep keys).
#include "tools/sortlast/commands.hpp"

#include "compositing/method.hpp"
#include "compositing/schedules/registry.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "scene/transfer_function.hpp"
#include "sim/model/platform.hpp"
#include "tools/accuracy/accuracy.hpp"
#include "tools/study/scenario.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace sortlast::cli {

namespace {
// What a run on the platform as a scenario's own takes instead of the datasheet values, and the
// compute host of its costs (case_setup.cpp's network values rule); "" when nothing is known.
std::string effective_network(const sim::PlatformSpec& p) {
  if (p.calibration.empty()) return "";
  sim::Calibration c;
  try {
    c = sim::load_calibration(p.calibration);
  } catch (const std::exception&) {
    return fmt::format("; costs {} unreadable", p.calibration);
  }
  std::string costs =
      fmt::format("; costs {}{}", std::filesystem::path(p.calibration).filename().string(),
                  c.compute_host.empty() ? "" : " (" + c.compute_host + ")");
  if (!c.network || c.network->platform != p.name) return costs;
  return fmt::format("; fitted {:.1f} MB/s {:.1f} us (its own scenarios; datasheet under "
                     "--platform){}",
                     c.network->bandwidth_Bps / 1e6, c.network->latency_s * 1e6, costs);
}
} // namespace

void register_list(CLI::App& app) {
  auto platform_dir = std::make_shared<std::string>(app::source_tree_path("platforms"));
  CLI::App* cmd = app.add_subcommand(
      "list", "List methods, schedules, codecs, platforms, topologies, models, volumes, presets");
  cmd->add_option("--platform-dir", *platform_dir, "where platform files are looked up")
      ->capture_default_str();
  cmd->callback([platform_dir] {
    fmt::print("methods (aliases; any <schedule>-<rect>-<codec> also works):\n");
    for (const Method& m : all_methods())
      fmt::print("  {:<12} {}\n", m.name, m.canonical());
    for (const Method& m : method_aliases())
      if (std::none_of(all_methods().begin(), all_methods().end(),
                       [&](const Method& s) { return s.name == m.name; }))
        fmt::print("  {:<12} {}\n", m.name, m.canonical());
    fmt::print("schedules:\n");
    for (const ScheduleInfo& s : schedule_list())
      fmt::print("  {:<32} {}\n", s.pattern, s.summary);
    fmt::print("rectangles: none, BR, MBR\ncodecs:");
    for (Codec c : all_codecs())
      fmt::print(" {}", to_string(c));
    fmt::print("\nplatforms (in {}):\n", *platform_dir);
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(*platform_dir))
      for (const auto& e : std::filesystem::directory_iterator(*platform_dir))
        if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      try { // calibration files sit beside the platforms: list only what loads as a platform
        const sim::PlatformSpec p = sim::load_platform(f.string(), *platform_dir);
        fmt::print("  {:<22} datasheet {:>7.1f} MB/s {:>6.1f} us, up to {} nodes{}\n",
                   f.stem().string(), p.bandwidth_Bps / 1e6, p.latency_s * 1e6, p.max_nodes,
                   effective_network(p));
      } catch (const std::exception&) {
      }
    }
    fmt::print("topologies ([topology] kind):\n");
    for (const sim::TopologyKind& k : sim::topology_kinds())
      fmt::print("  {:<10} {}\n", k.name, k.summary);
    fmt::print("network models: {}\naccuracy ladder:", fmt::join(sim::network_model_names(), ", "));
    for (const std::string& m : app::ladder_models())
      fmt::print(" {}", m);
    fmt::print("\nvolumes:");
    for (const std::string& v : phantom_names())
      fmt::print(" {}", v);
    fmt::print(" raw nrrd metaimage nifti dicom\ntransfer-function presets:");
    for (const std::string& t : transfer_function_preset_names())
      fmt::print(" {}", t);
    fmt::print(
        "\nsweep keys: scenario, n, method, views, screen, model, platform, processors_per_node, "
        "noise, seeds, crosstraffic, \"network.KEY\", \"mpi.KEY\", \"noise.KEY\", "
        "\"platform.KEY\", \"topology.KEY\", \"costs.NAME\"\n");
  });
}

} // namespace sortlast::cli
