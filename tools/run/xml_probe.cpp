#include "tools/run/xml_probe.hpp"

#include "sim/simgrid/xml_platform.hpp"
#include "tools/run/process_pool.hpp"

#include <fmt/format.h>
#include <map>
#include <stdexcept>

namespace sortlast::app {

sim::XmlPlatformFacts xml_platform_probe(const std::string& path) {
  // once a file per command: a sweep resolves its machine at every point
  static std::map<std::string, sim::XmlPlatformFacts> known;
  if (const auto it = known.find(path); it != known.end()) return it->second;
  nlohmann::json j;
  try {
    j = in_child([&] {
      const sim::XmlPlatformFacts f = sim::probe_xml_platform_here(path);
      return nlohmann::json{{"hosts", f.hosts}, {"cores", f.cores}, {"properties", f.properties}};
    });
  } catch (const std::runtime_error&) { // SimGrid stopped the process (its message is above)
    throw std::runtime_error(
        fmt::format("{}: SimGrid could not load it as a platform (its reason is above)", path));
  }
  if (j.contains("error")) throw std::runtime_error(j["error"].get<std::string>());
  sim::XmlPlatformFacts f;
  f.hosts = j.at("hosts").get<std::vector<std::string>>();
  f.cores = j.at("cores").get<int>();
  f.properties = j.at("properties").get<std::vector<std::pair<std::string, std::string>>>();
  return known.emplace(path, f).first->second;
}

void install_xml_platform_probe() {
  sim::set_xml_platform_probe(&xml_platform_probe);
}

} // namespace sortlast::app
