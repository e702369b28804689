#pragma once
// A compositing method is three independent choices: a schedule (who sends which region to
// whom, round by round: schedules/registry.hpp), a rectangle mode and a codec. Its canonical
// name is "<schedule>-<rect>-<codec>" (e.g. bswap-interleaved-MBR-RLE, radixk8x8-BR-raw); the
// study's seven methods keep their names as aliases. Code paths branch on the choices, never
// on the name.
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace sortlast {

enum class Splitting { Block, Interleaved };    // binary swap's two ways to halve a region
enum class RectMode { None, Single, Multiple }; // no rectangle, one BR, one span per scanline
// raw pixels, the study's RLE of blank runs, or a general-purpose byte codec applied to the
// packed raw pixels (the footprint's float RGBA, blanks included), one per line of
// codecs/byte_codec_list.def: zlib (deflate at kZlibLevel, codecs/codec.hpp) and LZ4 (its
// default fast mode).
enum class Codec {
  None,
  Rle,
#define SORTLAST_BYTE_CODEC(Enumerator, name, key) Enumerator,
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
};
// raw, RLE, then the byte codecs in their list's order
const std::vector<Codec>& all_codecs();

struct Method {
  std::string name;     // as the user wrote it (results report this name)
  std::string schedule; // a schedule name: bswap-block, radixk8x8, 23swap, ...
  RectMode rect = RectMode::Single;
  Codec codec = Codec::None;
  std::string canonical() const; // <schedule>-<rect>-<codec>
};

// The study's seven methods (BS, BSBRC, BSLC, BSLBR, BSLBRC, BSLMBR, BSLMBRC), in its order.
const std::array<Method, 7>& all_methods();
// Every alias: the study's seven, then the byte codecs on the study's interleaved rectangles
// (BSLBR-zlib, BSLBR-LZ4, BSLMBR-zlib, BSLMBR-LZ4: bswap-interleaved-{BR,MBR}-{zlib,LZ4}).
const std::vector<Method>& method_aliases();
// An alias of the study or a canonical name. Throws std::invalid_argument saying what is
// expected. The schedule part is checked when a schedule is made (it needs n).
Method method_by_name(std::string_view name);

std::string_view to_string(Splitting s);
std::string_view to_string(RectMode m); // none | BR | MBR
std::string_view to_string(Codec c);    // raw | RLE | a byte codec's name (zlib | LZ4)

} // namespace sortlast
