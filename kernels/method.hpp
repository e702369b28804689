#pragma once
// The seven compositing methods of the study as combinations of three independent choices.
// Code paths branch on the choices, never on the method name.
#include <array>
#include <string>
#include <string_view>

namespace sortlast {

enum class Splitting { Block, Interleaved };
enum class RectMode { None, Single, Multiple }; // no rectangle, one BR, one span per scanline
enum class Codec { None, Rle };

struct Method {
  std::string_view name;
  Splitting splitting;
  RectMode rect;
  Codec codec;
};

const std::array<Method, 7>& all_methods();
// Throws std::invalid_argument listing the valid names.
const Method& method_by_name(std::string_view name);

std::string_view to_string(Splitting s);
std::string_view to_string(RectMode m);
std::string_view to_string(Codec c);

} // namespace sortlast
