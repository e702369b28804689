// The star in SimGrid: a star zone, one split-duplex NIC per host (half the MPI latency each
// way) and, where it can bind, the backbone link in every route.
#include "sim/model/platform.hpp"

#include <fmt/format.h>
#include <simgrid/s4u.hpp>
#include <vector>

namespace sortlast::sim {

void build_star_zone(const PlatformSpec& spec, int nodes) {
  namespace sg4 = simgrid::s4u;
  auto* zone = sg4::create_star_zone(spec.name);
  // A FATPIPE backbone caps each flow alone at its bandwidth; at or above the NICs' bandwidth it
  // can never bind (every route also crosses two NICs), so it is left out of the routes. In the
  // routes it joined every flow of the frame into one component of SimGrid's sharing system,
  // which re-solved all of them at each flow's start and end: O(flows^2) a round, 64 % of a
  // 1024-processor replay (docs/performance.md). The rates, hence the results, are the same.
  const bool backbone_binds =
      spec.backbone != "FATPIPE" || spec.backbone_bandwidth_Bps < spec.bandwidth_Bps;
  sg4::Link* backbone =
      backbone_binds
          ? zone->create_link("backbone", spec.backbone_bandwidth_Bps)
                ->set_latency(0)
                ->set_sharing_policy(spec.backbone == "FATPIPE" ? sg4::Link::SharingPolicy::FATPIPE
                                                                : sg4::Link::SharingPolicy::SHARED)
          : nullptr;
  for (int i = 0; i < nodes; ++i) {
    sg4::Host* host = zone->create_host(fmt::format("node-{}", i), spec.host_speed_flops);
    host->set_core_count(spec.cores_per_node)->seal();
    // half the MPI latency on the way up, half on the way down
    sg4::Link* nic = zone->create_split_duplex_link(fmt::format("nic-{}", i), spec.bandwidth_Bps)
                         ->set_latency(spec.latency_s / 2);
    nic->seal();
    std::vector<sg4::LinkInRoute> up{sg4::LinkInRoute(nic, sg4::LinkInRoute::Direction::UP)};
    if (backbone) up.emplace_back(backbone);
    zone->add_route(host->get_netpoint(), nullptr, nullptr, nullptr, up, true);
    sg4::Link* lo = zone->create_link(fmt::format("loopback-{}", i), spec.loopback_bandwidth_Bps)
                        ->set_latency(spec.loopback_latency_s)
                        ->set_sharing_policy(sg4::Link::SharingPolicy::FATPIPE);
    zone->add_route(host->get_netpoint(), host->get_netpoint(), nullptr, nullptr,
                    {sg4::LinkInRoute(lo)}, false);
  }
  zone->seal(); // seals every link and host once (sealing one twice makes SimGrid's tracer
                // register it twice and stop)
}

} // namespace sortlast::sim
