#include "sim/model/platform.hpp"

#include <fmt/format.h>
#include <simgrid/s4u.hpp>
#include <stdexcept>
#include <vector>

// Building a platform spec in the SimGrid engine (the files are read by platform_file.cpp).
namespace sortlast::sim {

namespace {
// A fat tree, torus or dragonfly zone from SimGrid's cluster constructors: hosts and their
// loopbacks come from the callbacks, the zone makes the links between them.
void build_cluster_zone(const PlatformSpec& spec) {
  namespace sg4 = simgrid::s4u;
  const TopologySpec& t = spec.topology;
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
  const sg4::ClusterCallbacks callbacks(host, loopback, {});
  const double latency = spec.latency_s / t.nearest_links();
  const auto policy = sg4::Link::SharingPolicy::SPLITDUPLEX;
  sg4::NetZone* zone = nullptr;
  if (t.kind == "fat-tree") {
    zone = sg4::create_fatTree_zone(
        spec.name, nullptr,
        sg4::FatTreeParams(static_cast<unsigned>(t.down.size()), t.down, t.up, t.link_count),
        callbacks, spec.bandwidth_Bps, latency, policy);
  } else if (t.kind == "torus") {
    zone = sg4::create_torus_zone(spec.name, nullptr, t.dimensions, callbacks, spec.bandwidth_Bps,
                                  latency, policy);
  } else if (t.kind == "dragonfly") {
    zone = sg4::create_dragonfly_zone(spec.name, nullptr,
                                      sg4::DragonflyParams({t.groups, t.group_links},
                                                           {t.chassis, t.chassis_links},
                                                           {t.routers, t.router_links}, t.nodes),
                                      callbacks, spec.bandwidth_Bps, latency, policy);
  } else {
    throw std::invalid_argument(
        fmt::format("platform {}: unknown topology '{}'", spec.name, t.kind));
  }
  zone->seal(); // (SimGrid's zone sealed its own links already: see Simulation on --paje)
}
} // namespace

void build_platform(const PlatformSpec& spec, int nodes) {
  namespace sg4 = simgrid::s4u;
  if (nodes < 1 || nodes > spec.max_nodes)
    throw std::invalid_argument(fmt::format("platform {}: {} nodes requested, it has 1..{}",
                                            spec.name, nodes, spec.max_nodes));
  if (!spec.topology.star()) {
    if (nodes > spec.topology.hosts())
      throw std::invalid_argument(fmt::format("platform {}: {} nodes requested, its {} has {}",
                                              spec.name, nodes, spec.topology.kind,
                                              spec.topology.hosts()));
    build_cluster_zone(spec);
    return;
  }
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
