#pragma once
// Results compared between runs: the same document without the fields that legitimately change
// (wall times, the code version, where a view's work came from), at every depth.
#include <initializer_list>
#include <nlohmann/json.hpp>

namespace sortlast::testing {

inline nlohmann::json without_keys(nlohmann::json j, std::initializer_list<const char*> keys) {
  if (j.is_object()) {
    for (const char* k : keys)
      j.erase(k);
    for (auto& [k, v] : j.items())
      v = without_keys(v, keys);
  } else if (j.is_array()) {
    for (auto& v : j)
      v = without_keys(v, keys);
  }
  return j;
}

} // namespace sortlast::testing
