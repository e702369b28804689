#pragma once
// The contention-free time of one transfer on the modelled platform, as SimGrid's CM02 computes
// it for a lone flow: route latency + size / bottleneck rate, where the rate is also capped by
// the TCP window bound network/TCP-gamma / (2 x route latency) (SimGrid's default gamma is
// 4 MiB, which we leave as it is and account for here).
#include "platform.hpp"

#include <cstdint>

namespace sortlast::sim {

constexpr double kTcpGammaBytes = 4194304.0;

struct Route {
  double latency_s;
  double bandwidth_Bps;
};

// Between two processors: the loopback if they share a node, else NIC up, backbone, NIC down.
Route route_between(const PlatformSpec& p, int rank_a, int rank_b, int processors_per_node);

inline double transfer_seconds(const Route& r, double bytes) {
  double rate = r.bandwidth_Bps;
  if (r.latency_s > 0) rate = std::min(rate, kTcpGammaBytes / (2.0 * r.latency_s));
  return r.latency_s + bytes / rate;
}

} // namespace sortlast::sim
