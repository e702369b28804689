#pragma once
// The contention-free time of one transfer on the modelled platform, as SimGrid's CM02 computes
// it for a lone flow: route latency + size / bottleneck rate, where the rate is also capped by
// the TCP window bound network/TCP-gamma / (2 x route latency) (SimGrid's default gamma is
// 4 MiB, which we leave as it is and account for here).
#include "compositing/inprocess.hpp"
#include "sim/model/platform.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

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

// The one contention-free formula for a round's exchange, used by the dag model and the
// calibration: the headers of every direction at once, then (if any message carries data) the
// data of every direction at once. A processor's outgoing flows share its uplink and its
// incoming flows its downlink, so each phase takes one latency plus the larger of the bytes
// out and the bytes in over the route's rate (binary swap: the larger of the two directions).
// `route`: the slowest route among the round's peers.
inline double exchange_seconds(const Route& route, double header_out, double header_in,
                               double payload_out, double payload_in) {
  const double payload = std::max(payload_out, payload_in);
  return transfer_seconds(route, std::max(header_out, header_in)) +
         (payload > 0 ? transfer_seconds(route, payload) : 0.0);
}
// Latencies the exchange pays: one for the headers, one more if data moves.
inline int exchange_latencies(double payload_out, double payload_in) {
  return std::max(payload_out, payload_in) > 0 ? 2 : 1;
}

// The bytes a processor sends and receives in one round, headers and payloads apart (what
// reaches it comes from the senders' records).
struct RoundTraffic {
  double header_out = 0, header_in = 0, payload_out = 0, payload_in = 0;
  std::vector<int> peers; // everyone it sends to or receives from, ascending
};
// [rank][round - 1]; throws std::invalid_argument for a send to no processor or processors
// that disagree on the number of rounds.
std::vector<std::vector<RoundTraffic>> round_traffic(const std::vector<ProcessorTrace>& trace);
// The slowest of the routes from `rank` to its peers (largest latency, smallest rate).
Route slowest_route(const PlatformSpec& p, int rank, const std::vector<int>& peers,
                    int processors_per_node);

} // namespace sortlast::sim
