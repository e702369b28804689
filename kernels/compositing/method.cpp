#include "compositing/method.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

const std::array<Method, 7>& all_methods() {
  static const std::array<Method, 7> methods{{
      {"BS", "bswap-block", RectMode::Single, Codec::None},
      {"BSBRC", "bswap-block", RectMode::Single, Codec::Rle},
      {"BSLC", "bswap-interleaved", RectMode::None, Codec::Rle},
      {"BSLBR", "bswap-interleaved", RectMode::Single, Codec::None},
      {"BSLBRC", "bswap-interleaved", RectMode::Single, Codec::Rle},
      {"BSLMBR", "bswap-interleaved", RectMode::Multiple, Codec::None},
      {"BSLMBRC", "bswap-interleaved", RectMode::Multiple, Codec::Rle},
  }};
  return methods;
}

const std::vector<Method>& method_aliases() {
  static const std::vector<Method> aliases = [] {
    std::vector<Method> a(all_methods().begin(), all_methods().end());
    a.push_back({"BSLBR-zlib", "bswap-interleaved", RectMode::Single, Codec::Zlib});
    a.push_back({"BSLBR-LZ4", "bswap-interleaved", RectMode::Single, Codec::Lz4});
    a.push_back({"BSLMBR-zlib", "bswap-interleaved", RectMode::Multiple, Codec::Zlib});
    a.push_back({"BSLMBR-LZ4", "bswap-interleaved", RectMode::Multiple, Codec::Lz4});
    return a;
  }();
  return aliases;
}

std::string Method::canonical() const {
  return fmt::format("{}-{}-{}", schedule, to_string(rect), to_string(codec));
}

Method method_by_name(std::string_view name) {
  for (const Method& m : method_aliases())
    if (m.name == name) return m;
  // <schedule>-<rect>-<codec>: the schedule part may itself hold '-' (bswap-block)
  const auto expected = [&] {
    std::string aliases;
    for (const Method& m : method_aliases())
      aliases += (aliases.empty() ? "" : ", ") + m.name;
    return std::invalid_argument(fmt::format(
        "unknown method '{}': expected one of {} or <schedule>-<rect>-<codec> with rect none, BR "
        "or MBR and codec raw, RLE, zlib or LZ4 (e.g. bswap-interleaved-MBR-RLE, radixk8x8-BR-raw)",
        name, aliases));
  };
  const std::size_t c = name.rfind('-');
  if (c == std::string_view::npos || c == 0) throw expected();
  const std::size_t r = name.rfind('-', c - 1);
  if (r == std::string_view::npos || r == 0) throw expected();
  Method m;
  m.name = std::string(name);
  m.schedule = std::string(name.substr(0, r));
  const std::string_view rect = name.substr(r + 1, c - r - 1), codec = name.substr(c + 1);
  if (rect == "none")
    m.rect = RectMode::None;
  else if (rect == "BR")
    m.rect = RectMode::Single;
  else if (rect == "MBR")
    m.rect = RectMode::Multiple;
  else
    throw expected();
  if (codec == "raw")
    m.codec = Codec::None;
  else if (codec == "RLE")
    m.codec = Codec::Rle;
  else if (codec == "zlib")
    m.codec = Codec::Zlib;
  else if (codec == "LZ4")
    m.codec = Codec::Lz4;
  else
    throw expected();
  return m;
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
  switch (c) {
  case Codec::None:
    return "raw";
  case Codec::Rle:
    return "RLE";
  case Codec::Zlib:
    return "zlib";
  case Codec::Lz4:
    return "LZ4";
  }
  return "?";
}

} // namespace sortlast
