#include "sim/simgrid/zones/cluster_callbacks.hpp"

#include <fmt/format.h>

namespace sortlast::sim {

ClusterZoneArgs cluster_zone_args(const PlatformSpec& spec) {
  namespace sg4 = simgrid::s4u;
  // hosts and their loopbacks come from the callbacks, the zone makes the links between them
  auto host = [&spec](sg4::NetZone* zone, const std::vector<unsigned long>& /*coord*/,
                      unsigned long id) {
    sg4::Host* h = zone->create_host(fmt::format("node-{}", id), spec.host_speed_flops);
    h->set_core_count(spec.cores_per_node)->seal();
    return std::make_pair(h->get_netpoint(),
                          static_cast<simgrid::kernel::routing::NetPoint*>(nullptr));
  };
  auto loopback = [&spec](sg4::NetZone* zone, const std::vector<unsigned long>& /*coord*/,
                          unsigned long id) {
    return zone->create_link(fmt::format("loopback-{}", id), spec.loopback_bandwidth_Bps)
        ->set_latency(spec.loopback_latency_s)
        ->set_sharing_policy(sg4::Link::SharingPolicy::FATPIPE); // the zone's seal seals it
  };
  return {sg4::ClusterCallbacks(host, loopback, {}),
          spec.latency_s / spec.topology.nearest_links()};
}

} // namespace sortlast::sim
