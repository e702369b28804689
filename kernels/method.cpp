#include "method.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

const std::array<Method, 7>& all_methods() {
  static const std::array<Method, 7> methods{{
      {"BS", Splitting::Block, RectMode::Single, Codec::None},
      {"BSBRC", Splitting::Block, RectMode::Single, Codec::Rle},
      {"BSLC", Splitting::Interleaved, RectMode::None, Codec::Rle},
      {"BSLBR", Splitting::Interleaved, RectMode::Single, Codec::None},
      {"BSLBRC", Splitting::Interleaved, RectMode::Single, Codec::Rle},
      {"BSLMBR", Splitting::Interleaved, RectMode::Multiple, Codec::None},
      {"BSLMBRC", Splitting::Interleaved, RectMode::Multiple, Codec::Rle},
  }};
  return methods;
}

const Method& method_by_name(std::string_view name) {
  std::string valid;
  for (const Method& m : all_methods()) {
    if (m.name == name) return m;
    valid += (valid.empty() ? "" : ", ") + std::string(m.name);
  }
  throw std::invalid_argument(fmt::format("unknown method '{}': expected one of {}", name, valid));
}

std::string_view to_string(Splitting s) {
  return s == Splitting::Block ? "block" : "interleaved";
}
std::string_view to_string(RectMode m) {
  switch (m) {
  case RectMode::None:
    return "none";
  case RectMode::Single:
    return "BR";
  case RectMode::Multiple:
    return "MBR";
  }
  return "?";
}
std::string_view to_string(Codec c) {
  return c == Codec::None ? "none" : "RLE";
}

} // namespace sortlast
