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

// The file's columns: every record is an array of numbers in the order its column list names
// them, and the lists travel in the file, so the reader names a field the file lacks.
const std::vector<std::string>& counter_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v{"scanned",      "copied",       "runs_encoded",  "composited",
                               "runs_decoded", "rows_updated", "bytes_produced"};
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  v.emplace_back(#key "_compressed");                                                              \
  v.emplace_back(#key "_decompressed");
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
    return v;
  }();
  return names;
}
const std::vector<std::string> kSendColumns{"to", "header_bytes", "payload_bytes", "pixels"};
const std::vector<std::string> kReceiveColumns{"from", "in_front", "replaces", "bytes"};
const std::vector<std::string> kRegionColumns{"x0", "x1", "y_first", "y_step", "rows"};

std::vector<std::uint64_t> counter_row(const WorkCounters& c) {
  std::vector<std::uint64_t> v{c.scanned,      c.copied,       c.runs_encoded,  c.composited,
                               c.runs_decoded, c.rows_updated, c.bytes_produced};
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  v.push_back(c.key##_compressed);                                                                 \
  v.push_back(c.key##_decompressed);
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  return v;
}

// A row of `width` numbers (a malformed file throws nlohmann's type or size error).
const nlohmann::json& row(const nlohmann::json& j, std::size_t width, const char* what) {
  if (!j.is_array() || j.size() != width)
    throw std::runtime_error(fmt::format("a {} record of {} numbers, expected {}", what,
                                         j.is_array() ? j.size() : 0, width));
  return j;
}

WorkCounters counters_from_row(const nlohmann::json& j) {
  const nlohmann::json& r = row(j, counter_columns().size(), "counters");
  WorkCounters c;
  std::size_t i = 0;
  for (std::uint64_t* field : {&c.scanned, &c.copied, &c.runs_encoded, &c.composited,
                               &c.runs_decoded, &c.rows_updated, &c.bytes_produced})
    *field = r[i++].get<std::uint64_t>();
#define SORTLAST_BYTE_CODEC(Enumerator, name, key)                                                 \
  c.key##_compressed = r[i++].get<std::uint64_t>();                                                \
  c.key##_decompressed = r[i++].get<std::uint64_t>();
#include "compositing/codecs/byte_codec_list.def"
#undef SORTLAST_BYTE_CODEC
  return c;
}

nlohmann::json columns() {
  return {{"counters", counter_columns()},
          {"send", kSendColumns},
          {"receive", kReceiveColumns},
          {"region", kRegionColumns}};
}

// The file's columns must be this program's, name by name: a field it lacks is named.
void check_columns(const nlohmann::json& file) {
  const nlohmann::json ours = columns();
  for (const auto& [record, names] : ours.items()) {
    const nlohmann::json& theirs = file.at(record);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (i >= theirs.size() || theirs[i] != names[i])
        throw std::runtime_error(fmt::format("{} column {} is {}, expected \"{}\"", record, i,
                                             i < theirs.size() ? theirs[i].dump() : "missing",
                                             names[i].get<std::string>()));
    if (theirs.size() != names.size())
      throw std::runtime_error(
          fmt::format("{} has {} columns, expected {}", record, theirs.size(), names.size()));
  }
}
} // namespace

nlohmann::json trace_document(const CaseTrace& t) {
  return {{"schema", kTraceSchema},
          {"key", t.key},
          {"image_max_abs_error", t.image_max_abs_error},
          {"nonblank_final", t.nonblank_final},
          {"nonblank_p0_mean", t.nonblank_p0_mean},
          {"processors", t.processors}};
}

nlohmann::json trace_body(const CaseTrace& t) {
  nlohmann::json processors = nlohmann::json::array();
  for (const ProcessorTrace& p : t.processors) {
    nlohmann::json rounds = nlohmann::json::array();
    for (const StageRecord& s : p.stages) {
      nlohmann::json sends = nlohmann::json::array(), receives = nlohmann::json::array();
      for (const SendRecord& m : s.sends)
        sends.push_back({m.to, m.header_bytes, m.payload_bytes, m.pixels});
      for (const ReceiveRecord& m : s.receives)
        receives.push_back(
            {m.from, m.depth == Depth::ReceivedInFront ? 1 : 0, m.replaces ? 1 : 0, m.bytes});
      rounds.push_back({sends, receives, counter_row(s.pack), counter_row(s.absorb)});
    }
    const Region& r = p.final_region;
    processors.push_back(
        {counter_row(p.prepare), {r.x0, r.x1, r.y_first, r.y_step, r.rows}, rounds});
  }
  return {{"schema", kTraceSchema},
          {"key", t.key},
          {"image_max_abs_error", t.image_max_abs_error},
          {"nonblank_final", t.nonblank_final},
          {"nonblank_p0_mean", t.nonblank_p0_mean},
          {"columns", columns()},
          {"processors", processors}};
}

CaseTrace trace_from_body(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json schema = j.is_object() ? j.value("schema", nlohmann::json()) : j;
  if (schema != kTraceSchema)
    throw std::runtime_error(fmt::format("{}: work trace schema {}, this program reads {}", path,
                                         schema.dump(), kTraceSchema));
  try {
    check_columns(j.at("columns"));
    CaseTrace t;
    t.key = j.at("key");
    t.image_max_abs_error = j.at("image_max_abs_error");
    t.nonblank_final = j.at("nonblank_final");
    t.nonblank_p0_mean = j.at("nonblank_p0_mean");
    const nlohmann::json& processors = j.at("processors");
    t.processors.reserve(processors.size());
    for (const nlohmann::json& pj : processors) {
      const nlohmann::json& p = row(pj, 3, "processor");
      ProcessorTrace pt;
      pt.prepare = counters_from_row(p[0]);
      const nlohmann::json& r = row(p[1], kRegionColumns.size(), "region");
      pt.final_region = {r[0].get<int>(), r[1].get<int>(), r[2].get<int>(), r[3].get<int>(),
                         r[4].get<int>()};
      pt.stages.reserve(p[2].size());
      for (const nlohmann::json& sj : p[2]) {
        const nlohmann::json& s = row(sj, 4, "round");
        StageRecord st;
        for (const nlohmann::json& mj : s[0]) {
          const nlohmann::json& m = row(mj, kSendColumns.size(), "send");
          st.sends.push_back({m[0].get<int>(), m[1].get<std::uint64_t>(), m[2].get<std::uint64_t>(),
                              m[3].get<std::uint64_t>()});
        }
        for (const nlohmann::json& mj : s[1]) {
          const nlohmann::json& m = row(mj, kReceiveColumns.size(), "receive");
          st.receives.push_back(
              {m[0].get<int>(),
               m[1].get<int>() != 0 ? Depth::ReceivedInFront : Depth::ReceivedBehind,
               m[2].get<int>() != 0, m[3].get<std::uint64_t>()});
        }
        st.pack = counters_from_row(s[2]);
        st.absorb = counters_from_row(s[3]);
        pt.stages.push_back(std::move(st));
      }
      t.processors.push_back(std::move(pt));
    }
    return t;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: malformed work trace: {}", path, e.what()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: malformed work trace: {}", path, e.what()));
  }
}

void write_trace(const std::string& path, const CaseTrace& t) {
  const std::vector<std::uint8_t> body = nlohmann::json::to_cbor(trace_body(t));
  write_checked(path, kTraceMagic, kTraceTag, [&](std::ostream& os) {
    os.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
  });
}

namespace {
nlohmann::json read_body(const std::string& path) {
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
} // namespace

bool trace_file_intact(const std::string& path) {
  return open_checked(path, kTraceMagic, kTraceTag).state == CheckedEntry::State::Intact;
}

CaseTrace read_trace(const std::string& path) {
  return trace_from_body(read_body(path), path);
}

nlohmann::json read_trace_document(const std::string& path) {
  return trace_document(read_trace(path));
}

} // namespace app
} // namespace sortlast
