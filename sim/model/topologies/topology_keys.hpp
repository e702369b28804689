#pragma once
// Readers of [topology] keys, shared by the topology kinds' files: each fails through the
// reader ("FILE:LINE: topology.KEY: ...") for a missing or bad value.
#include "sim/model/toml_file.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sortlast::sim {

// The most hosts a topology may define (an int holds it, and SimGrid builds it in seconds).
constexpr std::int64_t kMaxTopologyHosts = 1 << 20;

// A positive integer key, at most kMaxTopologyHosts; `fallback` when absent and not required.
unsigned positive_int(TomlReader& r, const char* key, bool required, unsigned fallback = 0);
// An array of positive integers, each at most kMaxTopologyHosts; empty when absent and not
// required.
std::vector<unsigned> positive_ints(TomlReader& r, const char* key, bool required);

} // namespace sortlast::sim
