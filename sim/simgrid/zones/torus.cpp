// The torus in SimGrid: its torus zone, built whole.
#include "sim/simgrid/zones/cluster_callbacks.hpp"

#include <simgrid/s4u.hpp>

namespace sortlast::sim {

void build_torus_zone(const PlatformSpec& spec, int /*nodes*/) {
  namespace sg4 = simgrid::s4u;
  const ClusterZoneArgs a = cluster_zone_args(spec);
  sg4::create_torus_zone(spec.name, nullptr, spec.topology.dimensions, a.callbacks,
                         spec.bandwidth_Bps, a.latency_s, a.policy)
      ->seal(); // (SimGrid's zone sealed its own links already: see Simulation on --paje)
}

} // namespace sortlast::sim
