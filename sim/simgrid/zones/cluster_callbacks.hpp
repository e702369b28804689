#pragma once
// What SimGrid's cluster-zone constructors (fat tree, torus, dragonfly) need besides their
// shape: hosts node-<id> with the platform's speed and cores and a FATPIPE loopback each, the
// per-link latency and the links' sharing policy.
#include "sim/model/platform.hpp"

#include <simgrid/s4u.hpp>

namespace sortlast::sim {

struct ClusterZoneArgs {
  simgrid::s4u::ClusterCallbacks callbacks;
  double latency_s; // per link: the platform's latency over nearest_links()
  simgrid::s4u::Link::SharingPolicy policy = simgrid::s4u::Link::SharingPolicy::SPLITDUPLEX;
};
ClusterZoneArgs cluster_zone_args(const PlatformSpec& spec);

} // namespace sortlast::sim
