#include "sim/analytic/dag_model.hpp"

#include "sim/analytic/network_bound.hpp"

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/topological_sort.hpp>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

namespace {
enum Phase { kPack = 0, kExchange = 1, kAbsorb = 2 };
const char* kPhaseNames[] = {"pack", "exchange", "absorb"};
} // namespace

DagResult dag_model(const std::vector<ProcessorTrace>& trace, const PlatformSpec& platform, int ppn,
                    const CostModel& costs) {
  if (!platform.topology.star()) // route_between() knows the star's routes only
    throw std::invalid_argument(fmt::format(
        "the dag model knows the star topology only (platform {} is a {}): use a SimGrid model",
        platform.name, platform.topology.kind));
  // built once from its edge list: one allocation per array, not one per vertex and edge
  using Graph = boost::compressed_sparse_row_graph<boost::bidirectionalS>;
  const int n = static_cast<int>(trace.size());
  const int s = n == 0 ? 0 : static_cast<int>(trace[0].stages.size());
  auto id = [&](int r, int k, int phase) {
    return (static_cast<std::size_t>(r) * static_cast<std::size_t>(s) +
            static_cast<std::size_t>(k - 1)) *
               3 +
           static_cast<std::size_t>(phase);
  };
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  std::vector<double> weight(static_cast<std::size_t>(n * s * 3), 0.0);
  const auto traffic = round_traffic(trace);
  for (int k = 1; k <= s; ++k)
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      const StageRecord& mine = trace[i].stages[static_cast<std::size_t>(k - 1)];
      const RoundTraffic& t = traffic[i][static_cast<std::size_t>(k - 1)];
      weight[id(r, k, kPack)] = costs.pack_seconds(mine.pack);
      weight[id(r, k, kExchange)] =
          t.peers.empty() ? 0.0
                          : exchange_seconds(slowest_route(platform, r, t.peers, ppn), t.header_out,
                                             t.header_in, t.payload_out, t.payload_in);
      weight[id(r, k, kAbsorb)] = costs.absorb_seconds(mine.absorb);
      if (k > 1) edges.emplace_back(id(r, k - 1, kAbsorb), id(r, k, kPack));
      edges.emplace_back(id(r, k, kPack), id(r, k, kExchange));
      for (int q : t.peers) // every peer has posted its side
        edges.emplace_back(id(q, k, kPack), id(r, k, kExchange));
      edges.emplace_back(id(r, k, kExchange), id(r, k, kAbsorb));
    }
  const Graph g(boost::edges_are_unsorted_multi_pass, edges.begin(), edges.end(), weight.size());
  std::vector<std::size_t> order;
  boost::topological_sort(g, std::back_inserter(order)); // reverse topological order
  std::vector<double> start(weight.size(), 0.0), end(weight.size(), 0.0);
  std::vector<long> pred(weight.size(), -1);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::size_t v = *it;
    for (auto [e, e_end] = boost::in_edges(v, g); e != e_end; ++e) {
      const std::size_t u = boost::source(*e, g);
      if (pred[v] < 0 || end[u] > start[v]) { // the latest predecessor sets the start
        start[v] = end[u];
        pred[v] = static_cast<long>(u);
      }
    }
    end[v] = start[v] + weight[v];
  }
  DagResult out;
  std::size_t last = 0;
  for (int r = 0; r < n && s > 0; ++r)
    if (end[id(r, s, kAbsorb)] >= out.t_all) {
      out.t_all = end[id(r, s, kAbsorb)];
      last = id(r, s, kAbsorb);
    }
  for (int r = 0; r < n; ++r) {
    Breakdown b;
    for (int k = 1; k <= s; ++k) {
      b.cpy += weight[id(r, k, kPack)];
      b.syn += start[id(r, k, kExchange)] - end[id(r, k, kPack)];
      b.com += weight[id(r, k, kExchange)];
      b.cal += weight[id(r, k, kAbsorb)];
    }
    b.fin = s > 0 ? out.t_all - end[id(r, s, kAbsorb)] : 0.0;
    out.per_processor.push_back(b);
  }
  for (long v = s > 0 ? static_cast<long>(last) : -1; v >= 0;
       v = pred[static_cast<std::size_t>(v)]) {
    const auto u = static_cast<std::size_t>(v);
    const int phase = static_cast<int>(u % 3),
              k = static_cast<int>((u / 3) % static_cast<std::size_t>(s)) + 1,
              r = static_cast<int>(u / 3 / static_cast<std::size_t>(s));
    out.critical_path.insert(out.critical_path.begin(),
                             {r, k, kPhaseNames[phase], start[u], end[u]});
  }
  return out;
}

} // namespace sortlast::sim
