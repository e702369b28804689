// The torus: SimGrid's torus zone, [topology] dimensions = [d0, d1, ...]; neighbours are linked
// directly, dimension-order routing the short way round.
#include "sim/model/toml_file.hpp"
#include "sim/model/topologies/topology_keys.hpp"
#include "sim/model/topology.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace sortlast::sim {

TopologyKind torus_topology() {
  return {"torus",
          "SimGrid's torus: dimensions = [d0, d1, ...]",
          1,
          [](TomlReader& r, TopologySpec& s) {
            r.reject_unknown({"kind", "dimensions"});
            for (unsigned d : positive_ints(r, "dimensions", true))
              s.dimensions.push_back(d);
          },
          [](const TopologySpec& s) {
            double hosts = 1;
            for (unsigned long d : s.dimensions)
              hosts *= double(d);
            return hosts;
          },
          [](const TopologySpec& s) {
            return fmt::format("torus dimensions=[{}]", fmt::join(s.dimensions, ","));
          }};
}

} // namespace sortlast::sim
