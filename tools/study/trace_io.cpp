#include "tools/study/trace_io.hpp"

#include "tools/store/atomic_file.hpp"
#include "tools/store/checked_file.hpp"

#include <fmt/format.h>
#include <fstream>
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
// The file's first line (checked_file.hpp): the layout, so another version's file is told apart.
const std::string kTraceMagic = fmt::format("sortlast work trace {} (CBOR)", kTraceSchema);
const std::string kTraceTag = "work trace"; // the key line (the case's key is inside the body)
} // namespace

nlohmann::json trace_document(const CaseTrace& t) {
  return {{"schema", kTraceSchema},
          {"key", t.key},
          {"image_max_abs_error", t.image_max_abs_error},
          {"nonblank_final", t.nonblank_final},
          {"nonblank_p0_mean", t.nonblank_p0_mean},
          {"processors", t.processors}};
}

CaseTrace trace_from_document(const nlohmann::json& j, const std::string& path) {
  try {
    if (j.at("schema") != kTraceSchema)
      throw std::runtime_error(fmt::format("{}: work trace schema {}, this program reads {}", path,
                                           j.at("schema").dump(), kTraceSchema));
    CaseTrace t;
    t.key = j.at("key");
    t.image_max_abs_error = j.at("image_max_abs_error");
    t.nonblank_final = j.at("nonblank_final");
    t.nonblank_p0_mean = j.at("nonblank_p0_mean");
    t.processors = j.at("processors").get<std::vector<ProcessorTrace>>();
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: malformed work trace: {}", path, e.what()));
  }
}

void write_trace(const std::string& path, const CaseTrace& t) {
  const std::vector<std::uint8_t> body = nlohmann::json::to_cbor(trace_document(t));
  write_checked(path, kTraceMagic, kTraceTag, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
  });
}

nlohmann::json read_trace_document(const std::string& path) {
  CheckedEntry e = open_checked(path, kTraceMagic, kTraceTag);
  switch (e.state) {
  case CheckedEntry::State::Missing:
    throw std::runtime_error(fmt::format("{}: cannot open work trace", path));
  case CheckedEntry::State::Stale:
    throw std::runtime_error(
        fmt::format("{}: not a work trace this program reads ({})", path, e.problem));
  case CheckedEntry::State::Damaged:
    throw std::runtime_error(fmt::format("{}: damaged work trace ({})", path, e.problem));
  case CheckedEntry::State::Intact:
    break;
  }
  std::vector<std::uint8_t> body(e.size);
  e.body.read(reinterpret_cast<char*>(body.data()), static_cast<std::streamsize>(body.size()));
  if (static_cast<std::size_t>(e.body.gcount()) != body.size())
    throw std::runtime_error(fmt::format("{}: damaged work trace (shorter than it says)", path));
  try {
    return nlohmann::json::from_cbor(body);
  } catch (const nlohmann::json::exception& err) {
    throw std::runtime_error(fmt::format("{}: malformed work trace: {}", path, err.what()));
  }
}

bool trace_file_intact(const std::string& path) {
  return open_checked(path, kTraceMagic, kTraceTag).state == CheckedEntry::State::Intact;
}

CaseTrace read_trace(const std::string& path) {
  return trace_from_document(read_trace_document(path), path);
}

} // namespace app
} // namespace sortlast
