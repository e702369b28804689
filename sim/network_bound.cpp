#include "network_bound.hpp"

#include <algorithm>

namespace sortlast::sim {

Route route_between(const PlatformSpec& p, int a, int b, int ppn) {
  if (a / ppn == b / ppn) return {p.loopback_latency_s, p.loopback_bandwidth_Bps};
  return {p.latency_s, std::min(p.bandwidth_Bps, p.backbone_bandwidth_Bps)};
}

} // namespace sortlast::sim
