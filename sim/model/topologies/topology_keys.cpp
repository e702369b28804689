#include "sim/model/topologies/topology_keys.hpp"

#include <fmt/format.h>

namespace sortlast::sim {

unsigned positive_int(TomlReader& r, const char* key, bool required, unsigned fallback) {
  const toml::node* n = r.node(key);
  if (!n) {
    if (required) r.fail(nullptr, key, "missing (a positive integer)");
    return fallback;
  }
  if (!n->is_integer() || *n->value<std::int64_t>() < 1 ||
      *n->value<std::int64_t>() > kMaxTopologyHosts)
    r.fail(n, key, fmt::format("expected a positive integer (at most {})", kMaxTopologyHosts));
  return static_cast<unsigned>(*n->value<std::int64_t>());
}

std::vector<unsigned> positive_ints(TomlReader& r, const char* key, bool required) {
  const toml::node* n = r.node(key);
  if (!n) {
    if (required) r.fail(nullptr, key, "missing (an array of positive integers)");
    return {};
  }
  const toml::array* a = n->as_array();
  std::vector<unsigned> out;
  if (a)
    for (const toml::node& e : *a) {
      if (!e.is_integer() || *e.value<std::int64_t>() < 1 ||
          *e.value<std::int64_t>() > kMaxTopologyHosts) {
        a = nullptr;
        break;
      }
      out.push_back(static_cast<unsigned>(*e.value<std::int64_t>()));
    }
  if (!a || out.empty())
    r.fail(n, key,
           fmt::format("expected an array of positive integers (at most {})", kMaxTopologyHosts));
  return out;
}

} // namespace sortlast::sim
