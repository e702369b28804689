#include "sim/model/platform.hpp"

#include <fmt/format.h>
#include <stdexcept>
#include <vector>

// Building a platform spec in the SimGrid engine (the files are read by platform_file.cpp): one
// builder per topology kind, in zones/ (sim/model/topologies/topology_list.def).
namespace sortlast::sim {

#define SORTLAST_TOPOLOGY(key) void build_##key##_zone(const PlatformSpec& spec, int nodes);
#include "sim/model/topologies/topology_list.def"
#undef SORTLAST_TOPOLOGY

namespace {
using ZoneBuilder = void (*)(const PlatformSpec&, int);
// The builder of topology_kinds()[i], for each i (the same list, in the same order).
const std::vector<ZoneBuilder>& zone_builders() {
  static const std::vector<ZoneBuilder> builders{
#define SORTLAST_TOPOLOGY(key) build_##key##_zone,
#include "sim/model/topologies/topology_list.def"
#undef SORTLAST_TOPOLOGY
  };
  return builders;
}
} // namespace

void build_platform(const PlatformSpec& spec, int nodes) {
  if (nodes < 1 || nodes > spec.max_nodes)
    throw std::invalid_argument(fmt::format("platform {}: {} nodes requested, it has 1..{}",
                                            spec.name, nodes, spec.max_nodes));
  if (!spec.topology.star()) {
    if (nodes > spec.topology.hosts())
      throw std::invalid_argument(fmt::format("platform {}: {} nodes requested, its {} has {}",
                                              spec.name, nodes, spec.topology.kind,
                                              spec.topology.hosts()));
  }
  const std::vector<TopologyKind>& kinds = topology_kinds();
  for (std::size_t i = 0; i < kinds.size(); ++i)
    if (kinds[i].name == spec.topology.kind) return zone_builders()[i](spec, nodes);
  throw std::invalid_argument(
      fmt::format("platform {}: unknown topology '{}'", spec.name, spec.topology.kind));
}

} // namespace sortlast::sim
