// The dragonfly: SimGrid's dragonfly zone, groups x chassis x routers x nodes with parallel
// links between groups, chassis and routers; SimGrid's minimal routing.
#include "sim/model/toml_file.hpp"
#include "sim/model/topologies/topology_keys.hpp"
#include "sim/model/topology.hpp"

#include <fmt/format.h>

namespace sortlast::sim {

namespace {
void read_dragonfly(TomlReader& r, TopologySpec& s) {
  r.reject_unknown({"kind", "groups", "group_links", "chassis", "chassis_links", "routers",
                    "router_links", "nodes"});
  s.groups = positive_int(r, "groups", true);
  s.chassis = positive_int(r, "chassis", true);
  s.routers = positive_int(r, "routers", true);
  s.nodes = positive_int(r, "nodes", true);
  s.group_links = positive_int(r, "group_links", false, 1);
  s.chassis_links = positive_int(r, "chassis_links", false, 1);
  s.router_links = positive_int(r, "router_links", false, 1);
  if (s.groups > s.routers)
    r.fail(r.node("groups"), "groups",
           fmt::format("expected at most routers ({}): SimGrid's dragonfly links group g to "
                       "router g of every group's first chassis",
                       s.routers));
}
} // namespace

TopologyKind dragonfly_topology() {
  return {"dragonfly",
          "SimGrid's dragonfly: groups, chassis, routers, nodes (and their *_links)",
          2,
          read_dragonfly,
          [](const TopologySpec& s) { return double(s.groups) * s.chassis * s.routers * s.nodes; },
          [](const TopologySpec& s) {
            return fmt::format("dragonfly groups={} ({} links) chassis={} ({} links) routers={} "
                               "({} links) nodes={}",
                               s.groups, s.group_links, s.chassis, s.chassis_links, s.routers,
                               s.router_links, s.nodes);
          }};
}

} // namespace sortlast::sim
