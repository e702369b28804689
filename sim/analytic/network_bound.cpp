#include "sim/analytic/network_bound.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace sortlast::sim {

Route route_between(const PlatformSpec& p, int a, int b, int ppn) {
  if (a / ppn == b / ppn) return {p.loopback_latency_s, p.loopback_bandwidth_Bps};
  return {p.latency_s, std::min(p.bandwidth_Bps, p.backbone_bandwidth_Bps)};
}

std::vector<std::vector<RoundTraffic>> round_traffic(const std::vector<ProcessorTrace>& trace) {
  const std::size_t n = trace.size();
  const std::size_t rounds = n == 0 ? 0 : trace[0].stages.size();
  std::vector<std::vector<RoundTraffic>> out(n, std::vector<RoundTraffic>(rounds));
  for (std::size_t q = 0; q < n; ++q) {
    if (trace[q].stages.size() != rounds)
      throw std::invalid_argument("work trace: processors disagree on the number of rounds");
    for (std::size_t k = 0; k < rounds; ++k)
      for (const SendRecord& m : trace[q].stages[k].sends) {
        if (m.to < 0 || static_cast<std::size_t>(m.to) >= n || static_cast<std::size_t>(m.to) == q)
          throw std::invalid_argument(fmt::format("work trace: processor {} sends to {}", q, m.to));
        RoundTraffic& from = out[q][k];
        RoundTraffic& to = out[static_cast<std::size_t>(m.to)][k];
        from.header_out += double(m.header_bytes);
        from.payload_out += double(m.payload_bytes);
        to.header_in += double(m.header_bytes);
        to.payload_in += double(m.payload_bytes);
        from.peers.push_back(m.to);
        to.peers.push_back(static_cast<int>(q));
      }
  }
  for (auto& per_rank : out)
    for (RoundTraffic& t : per_rank) {
      std::sort(t.peers.begin(), t.peers.end());
      t.peers.erase(std::unique(t.peers.begin(), t.peers.end()), t.peers.end());
    }
  return out;
}

Route slowest_route(const PlatformSpec& p, int rank, const std::vector<int>& peers,
                    int processors_per_node) {
  Route route{0.0, std::numeric_limits<double>::infinity()};
  for (int q : peers) {
    const Route rq = route_between(p, rank, q, processors_per_node);
    route.latency_s = std::max(route.latency_s, rq.latency_s);
    route.bandwidth_Bps = std::min(route.bandwidth_Bps, rq.bandwidth_Bps);
  }
  return route;
}

} // namespace sortlast::sim
