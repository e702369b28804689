#include "sim/model/platform.hpp"

#include "compositing/near_names.hpp"

#include "sim/model/toml_file.hpp"
#include "sim/model/topologies/topology_keys.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <stdexcept>
#include <toml++/toml.h>
#include <vector>

namespace sortlast::sim {

namespace {
// An optional [lo, hi] of positive finite numbers with lo <= hi.
std::optional<std::pair<double, double>> range(TomlReader& r, const char* key) {
  const toml::node* n = r.node(key);
  if (!n) return std::nullopt;
  const auto interval = read_interval(*n, false);
  if (!interval) r.fail(n, key, "expected [low, high], positive, low <= high");
  return interval;
}

// A count (nodes, cores): a whole number in [1, kMaxTopologyHosts], so that it cannot wrap when
// it is stored as an int; 0 when it is absent and not required.
int count(TomlReader& r, const char* key, bool required = true) {
  const double v = r.positive(key, required);
  if (v != 0.0 && (v != std::floor(v) || v > double(kMaxTopologyHosts)))
    r.fail(r.node(key), key, fmt::format("expected a whole number in [1, {}]", kMaxTopologyHosts));
  return static_cast<int>(v);
}

// A table of the file's top level that is there: "FILE:LINE: KEY: expected a table" when it is
// not a table.
TomlReader table_reader(TomlReader& root, const char* key) {
  return root.nested(*root.subtable(key), key);
}

NoiseSpec read_noise(TomlReader& root) {
  TomlReader r = table_reader(root, "noise");
  r.reject_unknown({"detour_period_s", "detour_duration_s", "compute_jitter", "message_jitter_s"});
  NoiseSpec s;
  s.detour_period_s = r.non_negative("detour_period_s");
  s.detour_duration_s = r.non_negative("detour_duration_s");
  s.compute_jitter = r.non_negative("compute_jitter");
  s.message_jitter_s = r.non_negative("message_jitter_s");
  if (s.detour_duration_s > 0 && !(s.detour_duration_s < s.detour_period_s))
    r.fail(r.node("detour_duration_s"), "detour_duration_s",
           fmt::format("expected less than detour_period_s ({} s)", s.detour_period_s));
  return s;
}

ProtocolSpec read_protocol(TomlReader& root) {
  TomlReader r = table_reader(root, "mpi");
  r.reject_unknown({"overhead_s", "eager_threshold_bytes", "control_bytes"});
  ProtocolSpec s;
  s.ideal = false;
  s.overhead_s = r.non_negative("overhead_s");
  auto bytes = [&](const char* key, bool required) -> std::uint64_t {
    const toml::node* e = r.node(key);
    if (!e && !required) return 0;
    if (!e || !e->is_integer() || *e->value<std::int64_t>() < 0)
      r.fail(e, key, e ? "expected an integer >= 0" : "missing (bytes)");
    return static_cast<std::uint64_t>(*e->value<std::int64_t>());
  };
  s.eager_threshold_bytes = bytes("eager_threshold_bytes", true);
  s.control_bytes = bytes("control_bytes", false);
  return s;
}

TopologySpec read_topology(TomlReader& root) {
  TomlReader r = table_reader(root, "topology");
  TopologySpec s;
  const toml::node* k = r.node("kind");
  if (k) {
    if (!k->is_string())
      r.fail(k, "kind", fmt::format("expected one of {}", topology_kind_names()));
    s.kind = *k->value<std::string>();
  }
  const TopologyKind* kind = find_topology_kind(s.kind);
  if (!kind)
    r.fail(k, "kind", fmt::format("'{}', expected one of {}", s.kind, topology_kind_names()));
  kind->read(r, s);
  const double hosts = kind->hosts(s); // the product of the sizes, without overflow
  if (hosts > kMaxTopologyHosts)
    root.fail(root.node("topology"), "topology",
              fmt::format("defines {} hosts, expected at most {}", hosts, kMaxTopologyHosts));
  return s;
}
} // namespace

const std::vector<NetworkModelInfo>& network_models() {
  static const std::vector<NetworkModelInfo> models{
#define SORTLAST_NETWORK_MODEL(name, rung, summary, may_abort) {name, rung, summary, may_abort},
#include "sim/model/network_model_list.def"
#undef SORTLAST_NETWORK_MODEL
  };
  return models;
}

std::vector<std::string> network_model_names() {
  std::vector<std::string> names;
  for (const NetworkModelInfo& m : network_models())
    names.push_back(m.name);
  return names;
}

const std::string& check_network_model(const std::string& model) {
  for (const NetworkModelInfo& m : network_models())
    if (m.name == model) return m.name;
  throw std::invalid_argument(fmt::format("network model '{}': expected one of {}", model,
                                          fmt::join(network_model_names(), ", ")));
}

namespace {
// A platform file, not a calibration: it has a [platform] table (checked by its text, so that
// listing the platforms does not parse every file).
bool has_platform_table(const std::string& file) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("[platform]", 0) == 0) return true;
  return false;
}
} // namespace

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
  if (std::filesystem::path(name_or_path).extension() == ".xml") {
    if (!std::filesystem::exists(name_or_path))
      throw std::runtime_error(fmt::format("platform '{}': no such file", name_or_path));
    if (patch)
      throw std::runtime_error(fmt::format(
          "{}: a SimGrid XML platform takes no platform keys from a sweep (edit the XML)",
          name_or_path));
    return xml_platform_spec(name_or_path, probe_xml_platform(name_or_path));
  }
  if (!std::filesystem::exists(file)) {
    std::vector<std::string> known;
    if (std::filesystem::is_directory(platform_dir))
      for (const auto& e : std::filesystem::directory_iterator(platform_dir))
        if (e.path().extension() == ".toml" && has_platform_table(e.path().string()))
          known.push_back(e.path().stem().string());
    std::sort(known.begin(), known.end());
    // a name in another case ("10GbE", "Myrinet2000") is that platform
    if (!is_path)
      for (const std::string& k : known)
        if (equal_ignoring_case(k, name_or_path)) return load_platform(k, platform_dir, patch);
    const std::string nearest = is_path ? std::string() : nearest_name(name_or_path, known);
    throw std::runtime_error(
        fmt::format("platform '{}': {}no file {} (platforms in {}: {})", name_or_path,
                    nearest.empty() ? "" : fmt::format("did you mean {}? ", nearest), file,
                    platform_dir, fmt::join(known, ", ")));
  }
  toml::table root = parse_toml_file(file, "platform file");
  if (patch) merge_toml(root, *patch);
  TomlReader top(file, root, "");
  top.reject_unknown({"platform", "network", "noise", "mpi", "topology"});
  const toml::table* pt = root["platform"].as_table();
  const toml::table* nt = root["network"].as_table();
  if (!pt || !nt) top.fail_file("needs tables [platform] and [network]");
  TomlReader p = top.nested(*pt, "platform");
  TomlReader n = top.nested(*nt, "network");
  p.reject_unknown({"name", "max_nodes", "cores_per_node", "host_speed_flops", "calibration"});
  n.reject_unknown({"bandwidth_Bps", "latency_s", "backbone", "backbone_bandwidth_Bps",
                    "loopback_bandwidth_Bps", "loopback_latency_s", "smpi_bw_factor",
                    "smpi_lat_factor", "bandwidth_range_Bps", "latency_range_s", "bounds_source"});
  PlatformSpec s;
  s.file = file;
  // strings are typed like the numbers: `name = 5` is refused, not read as the file's stem
  s.name =
      p.get<std::string>("name", "a string").value_or(std::filesystem::path(file).stem().string());
  if (root.get("topology")) s.topology = read_topology(top);
  if (s.topology.star()) {
    s.max_nodes = count(p, "max_nodes");
  } else {
    // the topology's hosts are the limit; a max_nodes beside it must say the same
    s.max_nodes = s.topology.hosts();
    const double given = count(p, "max_nodes", false);
    if (given > 0 && given != s.max_nodes)
      p.fail(p.node("max_nodes"), "max_nodes",
             fmt::format("expected {}, the hosts of the {} topology (or leave it out)", s.max_nodes,
                         s.topology.kind));
    for (const char* key : {"backbone", "backbone_bandwidth_Bps"})
      if (nt->get(key))
        n.fail(nt->get(key), key,
               fmt::format("expected only with the star topology (the {} has no backbone)",
                           s.topology.kind));
  }
  s.cores_per_node = count(p, "cores_per_node");
  s.host_speed_flops = p.positive("host_speed_flops");
  s.calibration = p.get<std::string>("calibration", "a calibration file name").value_or("");
  if (!s.calibration.empty())
    s.calibration =
        (std::filesystem::path(file).parent_path() / s.calibration).lexically_normal().string();
  s.bandwidth_Bps = n.positive("bandwidth_Bps");
  s.latency_s = n.positive("latency_s");
  s.backbone = n.get<std::string>("backbone", "FATPIPE or SHARED").value_or("FATPIPE");
  if (s.backbone != "FATPIPE" && s.backbone != "SHARED")
    n.fail(n.node("backbone"), "backbone",
           fmt::format("'{}', expected FATPIPE or SHARED", s.backbone));
  s.backbone_bandwidth_Bps = n.positive("backbone_bandwidth_Bps", false);
  if (s.backbone_bandwidth_Bps == 0) s.backbone_bandwidth_Bps = s.bandwidth_Bps;
  if (!s.topology.star()) s.backbone = "none"; // results show it: the zone has no backbone
  s.loopback_bandwidth_Bps = n.positive("loopback_bandwidth_Bps");
  s.loopback_latency_s = n.positive("loopback_latency_s");
  s.bandwidth_range_Bps = range(n, "bandwidth_range_Bps");
  s.latency_range_s = range(n, "latency_range_s");
  s.network_bounds_source = n.get<std::string>("bounds_source", "a string").value_or("");
  s.smpi_bw_factor = n.get<std::string>("smpi_bw_factor", "\"size:factor;...\"").value_or("");
  s.smpi_lat_factor = n.get<std::string>("smpi_lat_factor", "\"size:factor;...\"").value_or("");
  if (root.get("noise")) s.noise = read_noise(top);
  if (root.get("mpi")) s.mpi = read_protocol(top);
  return s;
}

std::string cluster_xml(const PlatformSpec& spec, int nodes) {
  // ns-3 accepts only XML <cluster> platforms: the same hosts, NICs and backbone, declared.
  if (!spec.topology.star())
    throw std::invalid_argument(fmt::format(
        "platform {}: the ns-3 model runs the star topology only (an XML <cluster>); this one is "
        "a {}",
        spec.name, spec.topology.kind));
  // what sortlast reads back beside the network (xml_platform_spec): costs and MPI protocol
  std::string props;
  if (!spec.calibration.empty())
    props += fmt::format("    <prop id=\"sortlast.calibration\" value=\"{}\"/>\n",
                         std::filesystem::absolute(spec.calibration).lexically_normal().string());
  if (!spec.mpi.ideal)
    props +=
        fmt::format("    <prop id=\"sortlast.mpi.overhead_s\" value=\"{}\"/>\n"
                    "    <prop id=\"sortlast.mpi.eager_threshold_bytes\" value=\"{}\"/>\n"
                    "    <prop id=\"sortlast.mpi.control_bytes\" value=\"{}\"/>\n",
                    spec.mpi.overhead_s, spec.mpi.eager_threshold_bytes, spec.mpi.control_bytes);
  return fmt::format(
      "<?xml version='1.0'?>\n<!DOCTYPE platform SYSTEM \"https://simgrid.org/simgrid.dtd\">\n"
      "<platform version=\"4.1\">\n  <cluster id=\"{}\" prefix=\"node-\" suffix=\"\" "
      "radical=\"0-{}\" "
      "speed=\"{}f\" core=\"{}\" bw=\"{}Bps\" lat=\"{}s\" bb_bw=\"{}Bps\" "
      "bb_lat=\"0s\" sharing_policy=\"SPLITDUPLEX\" bb_sharing_policy=\"{}\">\n{}  </cluster>\n"
      "</platform>\n",
      spec.name, nodes - 1, spec.host_speed_flops, spec.cores_per_node, spec.bandwidth_Bps,
      spec.latency_s / 2, spec.backbone_bandwidth_Bps, spec.backbone, props);
}

} // namespace sortlast::sim
