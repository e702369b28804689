// The fat tree: SimGrid's fat-tree zone (d-mod-k routing), given per switch level by down, up
// and link_count, or by down and an oversubscription from which up is derived.
#include "sim/model/toml_file.hpp"
#include "sim/model/topologies/topology_keys.hpp"
#include "sim/model/topology.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace sortlast::sim {

namespace {
// The fat tree: down, up, link_count and oversubscription, checked and completed.
void read_fat_tree(TomlReader& r, TopologySpec& s) {
  r.reject_unknown({"kind", "levels", "down", "up", "link_count", "oversubscription"});
  s.down = positive_ints(r, "down", true);
  const std::size_t levels = s.down.size();
  if (r.node("levels") && positive_int(r, "levels", true) != levels)
    r.fail(r.node("levels"), "levels", fmt::format("expected {}, the length of down", levels));
  auto sized = [&](const char* key, std::vector<unsigned> v) {
    if (v.size() != levels)
      r.fail(r.node(key), key,
             fmt::format("expected {} values (one per level, as down), got {}", levels, v.size()));
    return v;
  };
  s.link_count = r.node("link_count") ? sized("link_count", positive_ints(r, "link_count", true))
                                      : std::vector<unsigned>(levels, 1);
  const double over = r.positive("oversubscription", false);
  const toml::node* over_node = r.node("oversubscription");
  if (r.node("up")) {
    s.up = sized("up", positive_ints(r, "up", true));
    if (over > 0)
      for (unsigned i = 1; i < levels; ++i)
        if (std::abs(s.oversubscription(i) - over) > 1e-9 * over)
          r.fail(over_node, "oversubscription",
                 fmt::format("expected {}, what down, up and link_count give at switch level {} "
                             "(or leave it out)",
                             s.oversubscription(i), i));
  } else {
    // derived: one leaf switch above each host; above that, every switch level has `over`
    // times fewer links up than down
    const double o = over > 0 ? over : 1.0;
    s.up.assign(levels, 1);
    for (unsigned i = 1; i < levels; ++i) {
      const double u = double(s.down[i - 1]) * s.link_count[i - 1] / (o * s.link_count[i]);
      if (!(u >= 1) || std::abs(u - std::round(u)) > 1e-9)
        r.fail(over_node, "oversubscription",
               fmt::format("expected a value that leaves every switch level a whole number of "
                           "up-links (level {}: {} x {} links down / ({} x link_count {}) = {})",
                           i, s.down[i - 1], s.link_count[i - 1], o, s.link_count[i], u));
      s.up[i] = static_cast<unsigned>(std::lround(u));
    }
  }
  if (levels == 1 && over > 0 && over != 1.0)
    r.fail(over_node, "oversubscription", "expected 1 (a one-level tree has no up-links)");
}

} // namespace

double TopologySpec::oversubscription(unsigned level) const {
  if (kind != "fat-tree" || level < 1 || level >= down.size()) return 1.0;
  return double(down[level - 1]) * link_count[level - 1] / (double(up[level]) * link_count[level]);
}

TopologyKind fat_tree_topology() {
  return {"fat-tree",
          "SimGrid's fat tree: down, up and link_count per level, or down and oversubscription",
          2,
          read_fat_tree,
          [](const TopologySpec& s) {
            double hosts = 1;
            for (unsigned d : s.down)
              hosts *= d;
            return hosts;
          },
          [](const TopologySpec& s) {
            return fmt::format("fat-tree down=[{}] up=[{}] link_count=[{}]", fmt::join(s.down, ","),
                               fmt::join(s.up, ","), fmt::join(s.link_count, ","));
          }};
}

} // namespace sortlast::sim
