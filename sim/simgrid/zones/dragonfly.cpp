// The dragonfly in SimGrid: its dragonfly zone (minimal routing), built whole.
#include "sim/simgrid/zones/cluster_callbacks.hpp"

#include <simgrid/s4u.hpp>

namespace sortlast::sim {

void build_dragonfly_zone(const PlatformSpec& spec, int /*nodes*/) {
  namespace sg4 = simgrid::s4u;
  const TopologySpec& t = spec.topology;
  const ClusterZoneArgs a = cluster_zone_args(spec);
  sg4::create_dragonfly_zone(spec.name, nullptr,
                             sg4::DragonflyParams({t.groups, t.group_links},
                                                  {t.chassis, t.chassis_links},
                                                  {t.routers, t.router_links}, t.nodes),
                             a.callbacks, spec.bandwidth_Bps, a.latency_s, a.policy)
      ->seal(); // (SimGrid's zone sealed its own links already: see Simulation on --paje)
}

} // namespace sortlast::sim
