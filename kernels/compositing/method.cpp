#include "compositing/method.hpp"

#include "compositing/near_names.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>
#include <string>
#include <vector>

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

const std::vector<Codec>& all_codecs() {
  static const std::vector<Codec> codecs{
      Codec::None,
      Codec::Rle,
#define SORTLAST_BYTE_CODEC(Enumerator, name, key) Codec::Enumerator,
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  };
  return codecs;
}

namespace {
// "raw, RLE, zlib or LZ4": every codec's name, for messages
std::string codec_names() {
  std::string names;
  const std::vector<Codec>& all = all_codecs();
  for (std::size_t i = 0; i < all.size(); ++i)
    names += fmt::format("{}{}",
                         i == 0                ? ""
                         : i + 1 == all.size() ? " or "
                                               : ", ",
                         to_string(all[i]));
  return names;
}
} // namespace

namespace {
// "did you mean BSLMBRC? " for an alias within two edits of `name`, else "".
std::string suggestion(std::string_view name) {
  std::vector<std::string> aliases;
  for (const Method& m : method_aliases())
    aliases.push_back(m.name);
  const std::string nearest = nearest_name(name, aliases);
  return nearest.empty() ? std::string() : fmt::format("did you mean {}? ", nearest);
}
} // namespace

Method method_by_name(std::string_view name) {
  for (const Method& m : method_aliases())
    if (m.name == name) return m;
  // the study's aliases in any case ("bslmbrc"): no two of them differ only in case
  for (const Method& m : method_aliases())
    if (equal_ignoring_case(m.name, name)) return m;
  // <schedule>-<rect>-<codec>: the schedule part may itself hold '-' (bswap-block)
  const auto expected = [&] {
    std::string aliases;
    for (const Method& m : method_aliases())
      aliases += (aliases.empty() ? "" : ", ") + m.name;
    return std::invalid_argument(fmt::format(
        "unknown method '{}': {}expected one of {} or <schedule>-<rect>-<codec> with rect none, "
        "BR or MBR and codec {} (e.g. bswap-interleaved-MBR-RLE, radixk8x8-BR-raw)",
        name, suggestion(name), aliases, codec_names()));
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
  const std::vector<Codec>& codecs = all_codecs();
  const auto known =
      std::find_if(codecs.begin(), codecs.end(), [&](Codec k) { return to_string(k) == codec; });
  if (known == codecs.end()) throw expected();
  m.codec = *known;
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
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  case Codec::Enumerator:                                                                          \
    return name;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  }
  return "?";
}

} // namespace sortlast
