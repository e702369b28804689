#include "sim/simgrid/xml_platform.hpp"

#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <simgrid/s4u.hpp>
#include <stdexcept>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

namespace {
// Natural order: digit runs compare as numbers, so c-2 comes before c-10 (SimGrid lists hosts
// by name as text, which would scramble ranks).
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i1 = i, j1 = j;
      while (i1 < a.size() && std::isdigit(static_cast<unsigned char>(a[i1])))
        ++i1;
      while (j1 < b.size() && std::isdigit(static_cast<unsigned char>(b[j1])))
        ++j1;
      const std::string x = a.substr(i, i1 - i), y = b.substr(j, j1 - j);
      const std::string xs = x.substr(std::min(x.find_first_not_of('0'), x.size()));
      const std::string ys = y.substr(std::min(y.find_first_not_of('0'), y.size()));
      if (xs.size() != ys.size()) return xs.size() < ys.size();
      if (xs != ys) return xs < ys;
      i = i1;
      j = j1;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j || (a.size() - i == b.size() - j && a < b);
}

void collect_properties(const sg4::NetZone* zone,
                        std::vector<std::pair<std::string, std::string>>& out) {
  if (const auto* props = zone->get_properties())
    for (const auto& [key, value] : *props)
      if (key.rfind("sortlast.", 0) == 0) out.emplace_back(key, value);
  for (const sg4::NetZone* child : zone->get_children())
    collect_properties(child, out);
}
} // namespace

XmlPlatformFacts load_xml_platform(const std::string& path) {
  sg4::Engine* engine = sg4::Engine::get_instance();
  try {
    engine->load_platform(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a platform SimGrid loads ({})", path, e.what()));
  }
  XmlPlatformFacts f;
  std::vector<sg4::Host*> hosts = engine->get_all_hosts();
  std::sort(hosts.begin(), hosts.end(), [](const sg4::Host* a, const sg4::Host* b) {
    return natural_less(a->get_name(), b->get_name());
  });
  f.cores = hosts.empty() ? 1 : hosts.front()->get_core_count();
  for (const sg4::Host* h : hosts) {
    f.hosts.push_back(h->get_name());
    f.cores = std::min(f.cores, h->get_core_count());
  }
  collect_properties(engine->get_netzone_root(), f.properties);
  std::sort(f.properties.begin(), f.properties.end());
  return f;
}

XmlPlatformFacts probe_xml_platform_here(const std::string& path) {
  int argc = 2;
  std::string name = "sortlast-platform-probe", log = "--log=root.thresh:critical";
  char* argv[] = {name.data(), log.data(), nullptr};
  sg4::Engine engine(&argc, argv);
  return load_xml_platform(path);
}

} // namespace sortlast::sim
