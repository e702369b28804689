#pragma once
// The textured CT-like phantoms belly-v3 and skull-v3 (see phantoms.hpp), built slice by slice.
#include "scene/volume.hpp"

#include <array>
#include <cstdint>
#include <string>

namespace sortlast::textured {

// Whether `name` is one of the textured phantoms.
bool is_textured(const std::string& name);
// Fills v (already sized dims, value map HU + 1024) with the named textured phantom.
void fill(const std::string& name, Volume& v, std::uint64_t seed, int threads);

} // namespace sortlast::textured
