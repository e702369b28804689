// The star: every node's NIC into one switch, whose backbone ([network] backbone) is FATPIPE (a
// full-bisection crossbar or Clos) or SHARED (a hub-like bottleneck). [topology] kind = "star"
// has no other key; the node count is the platform's max_nodes.
#include "sim/model/toml_file.hpp"
#include "sim/model/topology.hpp"

namespace sortlast::sim {

TopologyKind star_topology() {
  return {"star",
          "one switch, FATPIPE or SHARED backbone ([network] backbone)",
          2,
          [](TomlReader& r, TopologySpec&) { r.reject_unknown({"kind"}); },
          [](const TopologySpec&) { return 0.0; },
          [](const TopologySpec& s) { return s.kind; }};
}

} // namespace sortlast::sim
