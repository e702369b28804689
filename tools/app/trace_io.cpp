#include "trace_io.hpp"

#include "atomic_file.hpp"

#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

namespace sortlast {

// nlohmann's ADL hooks for the kernels' plain structs.
void to_json(nlohmann::json& j, const WorkCounters& c) {
  j = {c.scanned,      c.copied,       c.runs_encoded,  c.composited,
       c.runs_decoded, c.rows_updated, c.bytes_produced};
}
void from_json(const nlohmann::json& j, WorkCounters& c) {
  if (!j.is_array() || j.size() != 7) throw std::runtime_error("work counters: expected 7 numbers");
  c = {j[0], j[1], j[2], j[3], j[4], j[5], j[6]};
}
void to_json(nlohmann::json& j, const Region& r) {
  j = {r.x0, r.x1, r.y_first, r.y_step, r.rows};
}
void from_json(const nlohmann::json& j, Region& r) {
  if (!j.is_array() || j.size() != 5) throw std::runtime_error("region: expected 5 numbers");
  r = {j[0], j[1], j[2], j[3], j[4]};
}
void to_json(nlohmann::json& j, const StageRecord& s) {
  j = {{"partner", s.partner},
       {"partner_in_front", s.partner_depth == Depth::ReceivedInFront},
       {"header_bytes", s.header_bytes_sent},
       {"payload_bytes", s.payload_bytes_sent},
       {"bytes_received", s.bytes_received},
       {"pixels_sent", s.pixels_sent},
       {"pack", s.pack},
       {"absorb", s.absorb}};
}
void from_json(const nlohmann::json& j, StageRecord& s) {
  s.partner = j.at("partner");
  s.partner_depth =
      j.at("partner_in_front").get<bool>() ? Depth::ReceivedInFront : Depth::ReceivedBehind;
  s.header_bytes_sent = j.at("header_bytes");
  s.payload_bytes_sent = j.at("payload_bytes");
  s.bytes_received = j.at("bytes_received");
  s.pixels_sent = j.at("pixels_sent");
  s.pack = j.at("pack");
  s.absorb = j.at("absorb");
}
void to_json(nlohmann::json& j, const ProcessorTrace& p) {
  j = {{"prepare", p.prepare}, {"stages", p.stages}, {"final_region", p.final_region}};
}
void from_json(const nlohmann::json& j, ProcessorTrace& p) {
  p.prepare = j.at("prepare");
  p.stages = j.at("stages").get<std::vector<StageRecord>>();
  p.final_region = j.at("final_region");
}

namespace app {

void write_trace(const std::string& path, const CaseTrace& t) {
  const nlohmann::json j = {{"key", t.key},
                            {"image_max_abs_error", t.image_max_abs_error},
                            {"nonblank_final", t.nonblank_final},
                            {"nonblank_p0_mean", t.nonblank_p0_mean},
                            {"processors", t.processors}};
  write_atomically(path, [&](std::ostream& os) { os << j.dump() << '\n'; });
}

CaseTrace read_trace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open work trace", path));
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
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

} // namespace app
} // namespace sortlast
