#include "tools/study/trace_io.hpp"

#include "tools/store/atomic_file.hpp"
#include "tools/store/checked_file.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

namespace sortlast {

// nlohmann's ADL hooks for the kernels' plain structs: named fields, so a reader fails loudly on
// a missing one instead of shifting positions.
void to_json(nlohmann::json& j, const WorkCounters& c) {
  j = {{"scanned", c.scanned},
       {"copied", c.copied},
       {"runs_encoded", c.runs_encoded},
       {"composited", c.composited},
       {"runs_decoded", c.runs_decoded},
       {"rows_updated", c.rows_updated},
       {"bytes_produced", c.bytes_produced}};
  // the byte codecs' counters, named after their list (codecs/byte_codec_list.def)
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  j[#key "_compressed"] = c.key##_compressed;                                                      \
  j[#key "_decompressed"] = c.key##_decompressed;
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
}
void from_json(const nlohmann::json& j, WorkCounters& c) {
  c.scanned = j.at("scanned");
  c.copied = j.at("copied");
  c.runs_encoded = j.at("runs_encoded");
  c.composited = j.at("composited");
  c.runs_decoded = j.at("runs_decoded");
  c.rows_updated = j.at("rows_updated");
  c.bytes_produced = j.at("bytes_produced");
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  c.key##_compressed = j.at(#key "_compressed");                                                   \
  c.key##_decompressed = j.at(#key "_decompressed");
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
}
void to_json(nlohmann::json& j, const Region& r) {
  j = {{"x0", r.x0}, {"x1", r.x1}, {"y_first", r.y_first}, {"y_step", r.y_step}, {"rows", r.rows}};
}
void from_json(const nlohmann::json& j, Region& r) {
  r = {j.at("x0"), j.at("x1"), j.at("y_first"), j.at("y_step"), j.at("rows")};
}
void to_json(nlohmann::json& j, const SendRecord& s) {
  j = {{"to", s.to},
       {"header_bytes", s.header_bytes},
       {"payload_bytes", s.payload_bytes},
       {"pixels", s.pixels}};
}
void from_json(const nlohmann::json& j, SendRecord& s) {
  s = {j.at("to"), j.at("header_bytes"), j.at("payload_bytes"), j.at("pixels")};
}
void to_json(nlohmann::json& j, const ReceiveRecord& r) {
  j = {{"from", r.from},
       {"in_front", r.depth == Depth::ReceivedInFront},
       {"replaces", r.replaces},
       {"bytes", r.bytes}};
}
void from_json(const nlohmann::json& j, ReceiveRecord& r) {
  r.from = j.at("from");
  r.depth = j.at("in_front").get<bool>() ? Depth::ReceivedInFront : Depth::ReceivedBehind;
  r.replaces = j.at("replaces");
  r.bytes = j.at("bytes");
}
void to_json(nlohmann::json& j, const StageRecord& s) {
  j = {{"sends", s.sends}, {"receives", s.receives}, {"pack", s.pack}, {"absorb", s.absorb}};
}
void from_json(const nlohmann::json& j, StageRecord& s) {
  s.sends = j.at("sends").get<std::vector<SendRecord>>();
  s.receives = j.at("receives").get<std::vector<ReceiveRecord>>();
  s.pack = j.at("pack");
  s.absorb = j.at("absorb");
}
void to_json(nlohmann::json& j, const ProcessorTrace& p) {
  j = {{"prepare", p.prepare}, {"rounds", p.stages}, {"final_region", p.final_region}};
}
void from_json(const nlohmann::json& j, ProcessorTrace& p) {
  p.prepare = j.at("prepare");
  p.stages = j.at("rounds").get<std::vector<StageRecord>>();
  p.final_region = j.at("final_region");
}

namespace app {

namespace {
// The checksum is the object's first key (nlohmann orders keys): {"checksum":"xxxxxxxx",REST
// where "{" + REST is the object without it, byte for byte as dump() wrote it.
constexpr const char* kChecksumPrefix = "{\"checksum\":\"";
constexpr std::size_t kChecksumAt = 13;           // length of kChecksumPrefix
constexpr std::size_t kRestAt = kChecksumAt + 10; // 8 hex digits, '"' and ','

// Throws unless `text` carries a checksum that matches the bytes after it.
void verify_checksum(const std::string& path, const std::string& text) {
  if (text.compare(0, kChecksumAt, kChecksumPrefix) != 0 || text.size() < kRestAt + 1 ||
      text.compare(kChecksumAt + 8, 2, "\",") != 0)
    throw std::runtime_error(fmt::format("{}: work trace without its checksum", path));
  unsigned long stored = 0;
  if (std::sscanf(text.c_str() + kChecksumAt, "%8lx", &stored) != 1)
    throw std::runtime_error(fmt::format("{}: work trace checksum is not hexadecimal", path));
  std::string body = "{" + text.substr(kRestAt);
  while (!body.empty() && body.back() == '\n')
    body.pop_back();
  if (crc32_of(body.data(), body.size()) != stored)
    throw std::runtime_error(fmt::format("{}: damaged work trace (checksum mismatch)", path));
}
} // namespace

void write_trace(const std::string& path, const CaseTrace& t) {
  const nlohmann::json j = {{"schema", kTraceSchema},
                            {"key", t.key},
                            {"image_max_abs_error", t.image_max_abs_error},
                            {"nonblank_final", t.nonblank_final},
                            {"nonblank_p0_mean", t.nonblank_p0_mean},
                            {"processors", t.processors}};
  const std::string body = j.dump();
  const unsigned long crc = crc32_of(body.data(), body.size());
  write_atomically(path, [&](std::ostream& os) {
    os << fmt::format("{}{:08x}\",", kChecksumPrefix, crc);
    os.write(body.data() + 1, static_cast<std::streamsize>(body.size() - 1));
    os << '\n';
  });
}

CaseTrace read_trace(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open work trace", path));
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    CaseTrace t;
    if (j.at("schema") != kTraceSchema)
      throw std::runtime_error(fmt::format("{}: work trace schema {}, this program reads {}", path,
                                           j.at("schema").dump(), kTraceSchema));
    t.key = j.at("key");
    t.image_max_abs_error = j.at("image_max_abs_error");
    t.nonblank_final = j.at("nonblank_final");
    t.nonblank_p0_mean = j.at("nonblank_p0_mean");
    t.processors = j.at("processors").get<std::vector<ProcessorTrace>>();
    verify_checksum(path, text); // last: a hand-edited file is told which field it lacks first
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: malformed work trace: {}", path, e.what()));
  }
}

} // namespace app
} // namespace sortlast
