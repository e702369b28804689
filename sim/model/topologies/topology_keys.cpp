#include "sim/model/topologies/topology_keys.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

unsigned positive_int(const toml::table& t, const std::string& file, const char* key, bool required,
                      unsigned fallback) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required)
      throw std::runtime_error(fmt::format("{}:{}: topology.{}: missing (a positive integer)", file,
                                           t.source().begin.line, key));
    return fallback;
  }
  if (!n->is_integer() || *n->value<std::int64_t>() < 1 ||
      *n->value<std::int64_t>() > kMaxTopologyHosts)
    throw std::runtime_error(
        fmt::format("{}:{}: topology.{}: expected a positive integer (at most {})", file,
                    n->source().begin.line, key, kMaxTopologyHosts));
  return static_cast<unsigned>(*n->value<std::int64_t>());
}

std::vector<unsigned> positive_ints(const toml::table& t, const std::string& file, const char* key,
                                    bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required)
      throw std::runtime_error(
          fmt::format("{}:{}: topology.{}: missing (an array of positive integers)", file,
                      t.source().begin.line, key));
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
    throw std::runtime_error(
        fmt::format("{}:{}: topology.{}: expected an array of positive integers (at most {})", file,
                    n->source().begin.line, key, kMaxTopologyHosts));
  return out;
}

} // namespace sortlast::sim
