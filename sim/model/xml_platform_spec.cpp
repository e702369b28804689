// A SimGrid XML platform as a PlatformSpec: what sortlast needs beside the network, which
// stays in the file for SimGrid to build (sim/simgrid/simulation.cpp loads it).
#include "sim/model/platform.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <regex>
#include <set>
#include <stdexcept>

namespace sortlast::sim {

namespace {
XmlPlatformProbe g_probe = nullptr;

double number(const std::string& file, const std::string& key, const std::string& text,
              bool integer) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end == text.c_str() || *end != '\0' || !(v >= 0) ||
      (integer && v != static_cast<double>(static_cast<std::uint64_t>(v))))
    throw std::runtime_error(fmt::format("{}: property {} = \"{}\": expected {} >= 0", file, key,
                                         text, integer ? "an integer" : "a number"));
  return v;
}
} // namespace

void set_xml_platform_probe(XmlPlatformProbe probe) {
  g_probe = probe;
}

XmlPlatformFacts probe_xml_platform(const std::string& path) {
  if (!g_probe)
    throw std::logic_error(fmt::format("{}: no SimGrid loader set up to read XML platforms", path));
  return g_probe(path);
}

PlatformSpec xml_platform_spec(const std::string& path, const XmlPlatformFacts& facts) {
  PlatformSpec s;
  s.file = path;
  s.simgrid_xml = std::filesystem::absolute(path).lexically_normal().string();
  s.name = std::filesystem::path(path).stem().string();
  s.topology.kind = "simgrid-xml";
  s.backbone = "none"; // the file's routes say what is shared
  s.xml_hosts = facts.hosts;
  s.xml_file_hosts = facts.hosts;
  if (facts.hosts.empty())
    throw std::runtime_error(fmt::format("{}: a SimGrid platform without hosts", path));
  s.max_nodes = static_cast<int>(facts.hosts.size());
  s.cores_per_node = std::max(1, facts.cores);
  bool protocol = false;
  for (const auto& [key, value] : facts.properties) {
    if (key == "sortlast.calibration") {
      s.calibration =
          (std::filesystem::path(path).parent_path() / value).lexically_normal().string();
    } else if (key == "sortlast.mpi.overhead_s") {
      s.mpi.overhead_s = number(path, key, value, false);
      protocol = true;
    } else if (key == "sortlast.mpi.eager_threshold_bytes") {
      s.mpi.eager_threshold_bytes = static_cast<std::uint64_t>(number(path, key, value, true));
      protocol = true;
    } else if (key == "sortlast.mpi.control_bytes") {
      s.mpi.control_bytes = static_cast<std::uint64_t>(number(path, key, value, true));
    } else if (key == "sortlast.calibration_host_speed_flops") {
      s.xml_reference_speed_flops = number(path, key, value, false);
      if (!(s.xml_reference_speed_flops > 0))
        throw std::runtime_error(
            fmt::format("{}: property {} = \"{}\": expected flops > 0", path, key, value));
    } else {
      throw std::runtime_error(
          fmt::format("{}: unknown property {}: expected sortlast.calibration, "
                      "sortlast.calibration_host_speed_flops, sortlast.mpi.overhead_s, "
                      "sortlast.mpi.eager_threshold_bytes or sortlast.mpi.control_bytes",
                      path, key));
    }
  }
  s.mpi.ideal = !protocol;
  return s;
}

void select_xml_hosts(PlatformSpec& spec, const HostSelection& sel) {
  if (sel.empty()) return;
  const std::string file = spec.simgrid_xml;
  std::vector<std::string> chosen;
  if (!sel.names.empty()) {
    const std::set<std::string> all(spec.xml_file_hosts.begin(), spec.xml_file_hosts.end());
    std::set<std::string> seen;
    for (const std::string& name : sel.names) {
      if (!all.count(name))
        throw std::runtime_error(fmt::format("host '{}' is not in {} (its hosts run {} .. {})",
                                             name, file, spec.xml_file_hosts.front(),
                                             spec.xml_file_hosts.back()));
      if (!seen.insert(name).second)
        throw std::runtime_error(fmt::format("host '{}' is listed twice", name));
      chosen.push_back(name);
    }
  } else {
    std::regex re;
    try {
      re = std::regex(sel.match, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      throw std::runtime_error(
          fmt::format("match '{}': not a regular expression ({})", sel.match, e.what()));
    }
    for (const std::string& h : spec.xml_file_hosts)
      if (std::regex_match(h, re)) chosen.push_back(h);
    if (chosen.empty())
      throw std::runtime_error(fmt::format("match '{}' selects none of the hosts of {} ({} .. {})",
                                           sel.match, file, spec.xml_file_hosts.front(),
                                           spec.xml_file_hosts.back()));
  }
  spec.xml_hosts = std::move(chosen);
  spec.max_nodes = static_cast<int>(spec.xml_hosts.size());
}

} // namespace sortlast::sim
