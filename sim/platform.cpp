#include "platform.hpp"

#include "toml_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <simgrid/s4u.hpp>
#include <stdexcept>
#include <toml++/toml.h>
#include <vector>

namespace sortlast::sim {

namespace {
double positive(const toml::table& t, const std::string& file, const char* section, const char* key,
                bool required = true) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required)
      throw std::runtime_error(fmt::format("{}:{}: {}.{}: missing (a positive number)", file,
                                           t.source().begin.line, section, key));
    return 0.0;
  }
  if (!n->is_number() || !(*n->value<double>() > 0.0))
    throw std::runtime_error(fmt::format("{}:{}: {}.{}: expected a positive number", file,
                                         n->source().begin.line, section, key));
  return *n->value<double>();
}

void reject_unknown(const toml::table& t, const std::string& file, const char* section,
                    const std::vector<std::string>& known) {
  for (auto&& [k, v] : t)
    if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
      throw std::runtime_error(
          fmt::format("{}:{}: {}.{}: unknown key", file, v.source().begin.line, section, k.str()));
}
double non_negative(const toml::table& t, const std::string& file, const char* section,
                    const char* key) {
  const toml::node* n = t.get(key);
  if (!n) return 0.0;
  if (!n->is_number() || !(*n->value<double>() >= 0.0) || !std::isfinite(*n->value<double>()))
    throw std::runtime_error(fmt::format("{}:{}: {}.{}: expected a number >= 0", file,
                                         n->source().begin.line, section, key));
  return *n->value<double>();
}

NoiseSpec read_noise(const toml::node* node, const std::string& file) {
  const toml::table* t = node->as_table();
  if (!t)
    throw std::runtime_error(
        fmt::format("{}:{}: noise: expected a table", file, node->source().begin.line));
  reject_unknown(*t, file, "noise",
                 {"detour_period_s", "detour_duration_s", "compute_jitter", "message_jitter_s"});
  NoiseSpec s;
  s.detour_period_s = non_negative(*t, file, "noise", "detour_period_s");
  s.detour_duration_s = non_negative(*t, file, "noise", "detour_duration_s");
  s.compute_jitter = non_negative(*t, file, "noise", "compute_jitter");
  s.message_jitter_s = non_negative(*t, file, "noise", "message_jitter_s");
  if (s.detour_duration_s > 0 && !(s.detour_duration_s < s.detour_period_s))
    throw std::runtime_error(
        fmt::format("{}:{}: noise.detour_duration_s: expected less than detour_period_s ({} s)",
                    file, t->get("detour_duration_s")->source().begin.line, s.detour_period_s));
  return s;
}

ProtocolSpec read_protocol(const toml::node* node, const std::string& file) {
  const toml::table* t = node->as_table();
  if (!t)
    throw std::runtime_error(
        fmt::format("{}:{}: mpi: expected a table", file, node->source().begin.line));
  reject_unknown(*t, file, "mpi", {"overhead_s", "eager_threshold_bytes", "control_bytes"});
  ProtocolSpec s;
  s.ideal = false;
  s.overhead_s = non_negative(*t, file, "mpi", "overhead_s");
  auto bytes = [&](const char* key, bool required) -> std::uint64_t {
    const toml::node* e = t->get(key);
    if (!e && !required) return 0;
    if (!e || !e->is_integer() || *e->value<std::int64_t>() < 0)
      throw std::runtime_error(fmt::format("{}:{}: mpi.{}: {}", file,
                                           (e ? e->source() : t->source()).begin.line, key,
                                           e ? "expected an integer >= 0" : "missing (bytes)"));
    return static_cast<std::uint64_t>(*e->value<std::int64_t>());
  };
  s.eager_threshold_bytes = bytes("eager_threshold_bytes", true);
  s.control_bytes = bytes("control_bytes", false);
  return s;
}
} // namespace

const std::string& check_network_model(const std::string& model) {
  static const std::vector<std::string> models{"CM02", "LV08", "SMPI", "ns-3"};
  for (const std::string& m : models)
    if (m == model) return m;
  throw std::invalid_argument(
      fmt::format("network model '{}': expected one of CM02, LV08, SMPI, ns-3", model));
}

void merge_toml(toml::table& root, const toml::table& patch) {
  for (auto&& [key, value] : patch) {
    toml::node* mine = root.get(key);
    if (value.is_table() && mine && mine->is_table())
      merge_toml(*mine->as_table(), *value.as_table());
    else
      root.insert_or_assign(key, value);
  }
}

PlatformSpec load_platform(const std::string& name_or_path, const std::string& platform_dir,
                           const toml::table* patch) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       std::filesystem::path(name_or_path).extension() == ".toml";
  const std::string file =
      is_path ? name_or_path
              : (std::filesystem::path(platform_dir) / (name_or_path + ".toml")).string();
  if (!std::filesystem::exists(file)) {
    std::string known;
    if (std::filesystem::is_directory(platform_dir))
      for (const auto& e : std::filesystem::directory_iterator(platform_dir))
        if (e.path().extension() == ".toml" &&
            e.path().stem().string().find('-') == std::string::npos)
          known += (known.empty() ? "" : ", ") + e.path().stem().string();
    throw std::runtime_error(fmt::format("platform '{}': no file {} (platforms in {}: {})",
                                         name_or_path, file, platform_dir, known));
  }
  toml::table root = parse_toml_file(file, "platform file");
  if (patch) merge_toml(root, *patch);
  reject_unknown(root, file, "(top)", {"platform", "network", "noise", "mpi"});
  const toml::table* p = root["platform"].as_table();
  const toml::table* n = root["network"].as_table();
  if (!p || !n)
    throw std::runtime_error(fmt::format("{}: needs tables [platform] and [network]", file));
  reject_unknown(*p, file, "platform",
                 {"name", "max_nodes", "cores_per_node", "host_speed_flops", "calibration"});
  reject_unknown(*n, file, "network",
                 {"bandwidth_Bps", "latency_s", "backbone", "backbone_bandwidth_Bps",
                  "loopback_bandwidth_Bps", "loopback_latency_s", "smpi_bw_factor",
                  "smpi_lat_factor"});
  PlatformSpec s;
  s.file = file;
  s.name = (*p)["name"].value_or(std::filesystem::path(file).stem().string());
  s.max_nodes = static_cast<int>(positive(*p, file, "platform", "max_nodes"));
  s.cores_per_node = static_cast<int>(positive(*p, file, "platform", "cores_per_node"));
  s.host_speed_flops = positive(*p, file, "platform", "host_speed_flops");
  s.calibration = (*p)["calibration"].value_or(std::string());
  if (!s.calibration.empty())
    s.calibration =
        (std::filesystem::path(file).parent_path() / s.calibration).lexically_normal().string();
  s.bandwidth_Bps = positive(*n, file, "network", "bandwidth_Bps");
  s.latency_s = positive(*n, file, "network", "latency_s");
  s.backbone = (*n)["backbone"].value_or(std::string("FATPIPE"));
  if (s.backbone != "FATPIPE" && s.backbone != "SHARED")
    throw std::runtime_error(
        fmt::format("{}: network.backbone: '{}', expected FATPIPE or SHARED", file, s.backbone));
  s.backbone_bandwidth_Bps = positive(*n, file, "network", "backbone_bandwidth_Bps", false);
  if (s.backbone_bandwidth_Bps == 0) s.backbone_bandwidth_Bps = s.bandwidth_Bps;
  s.loopback_bandwidth_Bps = positive(*n, file, "network", "loopback_bandwidth_Bps");
  s.loopback_latency_s = positive(*n, file, "network", "loopback_latency_s");
  s.smpi_bw_factor = (*n)["smpi_bw_factor"].value_or(std::string());
  s.smpi_lat_factor = (*n)["smpi_lat_factor"].value_or(std::string());
  if (const toml::node* t = root.get("noise")) s.noise = read_noise(t, file);
  if (const toml::node* t = root.get("mpi")) s.mpi = read_protocol(t, file);
  return s;
}

std::string cluster_xml(const PlatformSpec& spec, int nodes) {
  // ns-3 accepts only XML <cluster> platforms: the same hosts, NICs and backbone, declared.
  return fmt::format(
      "<?xml version='1.0'?>\n<!DOCTYPE platform SYSTEM \"https://simgrid.org/simgrid.dtd\">\n"
      "<platform version=\"4.1\">\n  <cluster id=\"{}\" prefix=\"node-\" suffix=\"\" "
      "radical=\"0-{}\" "
      "speed=\"{}f\" core=\"{}\" bw=\"{}Bps\" lat=\"{}s\" bb_bw=\"{}Bps\" bb_lat=\"0s\" "
      "sharing_policy=\"SPLITDUPLEX\" bb_sharing_policy=\"{}\"/>\n</platform>\n",
      spec.name, nodes - 1, spec.host_speed_flops, spec.cores_per_node, spec.bandwidth_Bps,
      spec.latency_s / 2, spec.backbone_bandwidth_Bps, spec.backbone);
}

void build_platform(const PlatformSpec& spec, int nodes) {
  namespace sg4 = simgrid::s4u;
  if (nodes < 1 || nodes > spec.max_nodes)
    throw std::invalid_argument(fmt::format("platform {}: {} nodes requested, it has 1..{}",
                                            spec.name, nodes, spec.max_nodes));
  auto* zone = sg4::create_star_zone(spec.name);
  sg4::Link* backbone =
      zone->create_link("backbone", spec.backbone_bandwidth_Bps)
          ->set_latency(0)
          ->set_sharing_policy(spec.backbone == "FATPIPE" ? sg4::Link::SharingPolicy::FATPIPE
                                                          : sg4::Link::SharingPolicy::SHARED);
  for (int i = 0; i < nodes; ++i) {
    sg4::Host* host = zone->create_host(fmt::format("node-{}", i), spec.host_speed_flops);
    host->set_core_count(spec.cores_per_node)->seal();
    // half the MPI latency on the way up, half on the way down
    sg4::Link* nic = zone->create_split_duplex_link(fmt::format("nic-{}", i), spec.bandwidth_Bps)
                         ->set_latency(spec.latency_s / 2);
    nic->seal();
    zone->add_route(
        host->get_netpoint(), nullptr, nullptr, nullptr,
        {sg4::LinkInRoute(nic, sg4::LinkInRoute::Direction::UP), sg4::LinkInRoute(backbone)}, true);
    sg4::Link* lo = zone->create_link(fmt::format("loopback-{}", i), spec.loopback_bandwidth_Bps)
                        ->set_latency(spec.loopback_latency_s)
                        ->set_sharing_policy(sg4::Link::SharingPolicy::FATPIPE);
    zone->add_route(host->get_netpoint(), host->get_netpoint(), nullptr, nullptr,
                    {sg4::LinkInRoute(lo)}, false);
  }
  zone->seal(); // seals every link and host once (sealing one twice makes SimGrid's tracer
                // register it twice and stop)
}

} // namespace sortlast::sim
