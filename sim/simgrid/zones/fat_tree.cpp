// The fat tree in SimGrid: its fat-tree zone (d-mod-k routing), built whole.
#include "sim/simgrid/zones/cluster_callbacks.hpp"

#include <simgrid/s4u.hpp>

namespace sortlast::sim {

void build_fat_tree_zone(const PlatformSpec& spec, int /*nodes*/) {
  namespace sg4 = simgrid::s4u;
  const TopologySpec& t = spec.topology;
  const ClusterZoneArgs a = cluster_zone_args(spec);
  sg4::create_fatTree_zone(
      spec.name, nullptr,
      sg4::FatTreeParams(static_cast<unsigned>(t.down.size()), t.down, t.up, t.link_count),
      a.callbacks, spec.bandwidth_Bps, a.latency_s, a.policy)
      ->seal(); // (SimGrid's zone sealed its own links already: see Simulation on --paje)
}

} // namespace sortlast::sim
