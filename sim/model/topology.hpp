#pragma once
// How a platform's nodes are connected ([topology] in a platform file), and the registry of the
// kinds (topologies/topology_list.def, one file per kind in topologies/).
#include "sim/model/toml_file.hpp"

#include <string>
#include <vector>

namespace sortlast::sim {

// [topology]: how the nodes are connected. Every kind has one host per node, named node-0 ...
// in rank order, with a loopback link for traffic inside a node, and full-duplex links of the
// platform's bandwidth_Bps (SPLITDUPLEX: each direction has its own). Latency: latency_s is
// the one-way latency between the two nearest distinct hosts; every link of the topology
// carries latency_s / nearest_links(), so a route of h links costs h x that.
struct TopologySpec {
  std::string kind = "star"; // a name of topology_kinds(): star | fat-tree | torus | dragonfly

  // fat-tree (SimGrid's FatTreeParams), per switch level i = 1..L from the leaves up, 0-based:
  // down[i-1] elements below a level-i switch, up[i-1] level-i switches above an element of
  // level i-1, link_count[i-1] parallel links between two connected elements. Hosts: the
  // product of down. Routing: SimGrid's d-mod-k. A level-i switch (i < L) has
  // down[i-1] x link_count[i-1] links down and up[i] x link_count[i] up: their ratio is its
  // oversubscription.
  std::vector<unsigned> down, up, link_count;
  // torus: the size of each dimension; host id = x0 + d0 (x1 + d1 (x2 + ...)); dimension-order
  // routing the short way round. Hosts: the product.
  std::vector<unsigned long> dimensions;
  // dragonfly: groups x chassis (per group) x routers (per chassis) x nodes (per router), and
  // the parallel links (bandwidth multiplied) between groups (blue), between chassis of a group
  // (black) and between routers of a chassis (green); a node's link to its router is one link.
  // Host id = ((group x chassis + c) x routers + r) x nodes + n. SimGrid's minimal routing.
  unsigned groups = 0, group_links = 1, chassis = 0, chassis_links = 1, routers = 0,
           router_links = 1, nodes = 0;

  bool star() const { return kind == "star"; }
  // The hosts the topology defines (0 for the star: max_nodes decides).
  int hosts() const;
  // Links on the route between the two nearest distinct hosts: 2 (host-switch-host) for the
  // star, fat-tree and dragonfly, 1 for the torus (neighbours are linked directly).
  int nearest_links() const;
  // Oversubscription of the fat tree's level-i switches, 1 <= i < levels (1 for other kinds).
  double oversubscription(unsigned level) const;
  // One line, e.g. "fat-tree down=[16,4] up=[1,4] link_count=[1,1]" (results and messages).
  std::string describe() const;
};

// One kind of topology: what its file in topologies/ provides.
struct TopologyKind {
  std::string name;    // [topology] kind
  std::string summary; // one line for `sortlast list`
  int nearest_links;   // see TopologySpec::nearest_links
  // Reads the kind's keys of [topology] (kind itself is read) into `s`, through a reader of
  // section "topology"; fails "FILE:LINE: topology.KEY: ..." for an unknown, missing or bad key.
  void (*read)(TomlReader& r, TopologySpec& s);
  // The hosts `s` defines, as a double so that a product too large for an int is caught
  // (0 for the star).
  double (*hosts)(const TopologySpec& s);
  std::string (*describe)(const TopologySpec& s);
};

// Every kind, in topology_list.def's order.
const std::vector<TopologyKind>& topology_kinds();
// The kind named `name`; nullptr if there is none.
const TopologyKind* find_topology_kind(const std::string& name);
// "star, fat-tree, torus, dragonfly": the names, for messages.
std::string topology_kind_names();

} // namespace sortlast::sim
