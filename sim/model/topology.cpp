#include "sim/model/topology.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

// one function per line of topologies/topology_list.def, each in topologies/<key>.cpp
#define SORTLAST_TOPOLOGY(key) TopologyKind key##_topology();
#include "sim/model/topologies/topology_list.def"
#undef SORTLAST_TOPOLOGY

const std::vector<TopologyKind>& topology_kinds() {
  static const std::vector<TopologyKind> kinds{
#define SORTLAST_TOPOLOGY(key) key##_topology(),
#include "sim/model/topologies/topology_list.def"
#undef SORTLAST_TOPOLOGY
  };
  return kinds;
}

const TopologyKind* find_topology_kind(const std::string& name) {
  for (const TopologyKind& k : topology_kinds())
    if (k.name == name) return &k;
  return nullptr;
}

std::string topology_kind_names() {
  std::string names;
  for (const TopologyKind& k : topology_kinds())
    names += (names.empty() ? "" : ", ") + k.name;
  return names;
}

namespace {
const TopologyKind& kind_of(const TopologySpec& s) {
  const TopologyKind* k = find_topology_kind(s.kind);
  if (!k)
    throw std::invalid_argument(
        fmt::format("unknown topology '{}': expected one of {}", s.kind, topology_kind_names()));
  return *k;
}
} // namespace

int TopologySpec::hosts() const {
  return static_cast<int>(kind_of(*this).hosts(*this));
}
int TopologySpec::nearest_links() const {
  return kind_of(*this).nearest_links;
}
std::string TopologySpec::describe() const {
  if (kind == "simgrid-xml") return "a SimGrid XML platform (its own zones and routes)";
  return kind_of(*this).describe(*this);
}

} // namespace sortlast::sim
