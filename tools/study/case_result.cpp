#include "tools/study/case_result.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace sortlast::app {

void to_json(nlohmann::json& j, const BreakdownMs& b) {
  j = nlohmann::json::object();
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
    j[kBreakdownParts[i]] = b[i];
}

void from_json(const nlohmann::json& j, BreakdownMs& b) {
  for (std::size_t i = 0; i < kBreakdownPartCount; ++i)
    b[i] = j.at(kBreakdownParts[i]).get<double>();
}

double t_all_spread_ms(const CaseDocument& d) {
  double lo = 1e300, hi = -1e300;
  for (const BreakdownMs& p : d.per_proc) {
    lo = std::min(lo, p.all());
    hi = std::max(hi, p.all());
  }
  return hi - lo;
}

nlohmann::json to_json(const CaseDocument& d) {
  nlohmann::json j;
  j["schema"] = kCaseSchema;
  j["method"] = d.method;
  j["n"] = d.n;
  j["view"] = d.view;
  j["seeds"] = d.per_seed.size();
  j["breakdown_ms_per_seed"] = d.per_seed;
  j["breakdown_ms_per_proc"] = d.per_proc;
  j["bytes_per_round_per_proc"] = d.bytes_per_round_per_proc;
  j["bytes_sent_total"] = d.bytes_sent_total;
  j["bytes_counted_total"] = d.bytes_counted_total;
  j["image_max_abs_error"] = d.image_max_abs_error;
  j["nonblank_final"] = d.nonblank_final;
  j["nonblank_p0_mean"] = d.nonblank_p0_mean;
  j["trace_replayed"] = d.trace_replayed;
  j["wall_s"] = d.wall_s;
  return j;
}

nlohmann::json to_json(const CaseResult& c) {
  return c;
}

namespace {
// An integer >= 0 (nlohmann keeps non-negative integers signed or unsigned).
bool is_count(const nlohmann::json& v) {
  return v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
}

// Reads one case file's fields, failing "WHERE: case file <what>" at the first problem.
class CaseFileReader {
public:
  CaseFileReader(const nlohmann::json& j, const std::string& where) : j_(j), where_(where) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(fmt::format("{}: case file {}", where_, what));
  }
  const nlohmann::json& field(const char* key) const {
    if (!j_.contains(key)) fail(fmt::format("has no \"{}\"", key));
    return j_[key];
  }
  double number(const char* key) const {
    const nlohmann::json& v = field(key);
    if (!v.is_number()) fail(fmt::format("has no number \"{}\"", key));
    return v.get<double>();
  }
  std::uint64_t count(const char* key) const {
    const nlohmann::json& v = field(key);
    if (!is_count(v)) fail(fmt::format("has no count (an integer >= 0) \"{}\"", key));
    return v.get<std::uint64_t>();
  }
  // A list of breakdown objects, each with every part a number.
  std::vector<BreakdownMs> breakdowns(const char* key) const {
    const nlohmann::json& list = field(key);
    if (!list.is_array()) fail(fmt::format("has no list \"{}\"", key));
    std::vector<BreakdownMs> out;
    for (std::size_t r = 0; r < list.size(); ++r) {
      BreakdownMs b;
      for (std::size_t i = 0; i < kBreakdownPartCount; ++i) {
        const char* part = kBreakdownParts[i];
        if (!list[r].is_object() || !list[r].contains(part) || !list[r][part].is_number())
          fail(fmt::format("has no number \"{}\" in {}[{}]", part, key, r));
        b[i] = list[r][part].get<double>();
      }
      out.push_back(b);
    }
    return out;
  }

private:
  const nlohmann::json& j_;
  const std::string& where_;
};
} // namespace

CaseDocument case_document_from_json(const nlohmann::json& j, const std::string& where) {
  const CaseFileReader r(j, where);
  if (!j.is_object()) r.fail("is not a JSON object");
  const nlohmann::json* schema = j.contains("schema") ? &j["schema"] : nullptr;
  if (!schema || !schema->is_number_integer() || schema->get<long long>() != kCaseSchema)
    r.fail(fmt::format("has schema {}, expected {} (written by another version of sortlast: "
                       "run the case again)",
                       !schema ? std::string("1 (no \"schema\" field)") : schema->dump(),
                       kCaseSchema));
  for (const char* key :
       {"method", "n", "view", "breakdown_ms_per_proc", "seeds", "breakdown_ms_per_seed",
        "bytes_per_round_per_proc", "bytes_sent_total", "bytes_counted_total",
        "image_max_abs_error", "nonblank_final", "nonblank_p0_mean", "wall_s"})
    r.field(key);
  CaseDocument d;
  const nlohmann::json& procs = j["breakdown_ms_per_proc"];
  if (!procs.is_array() || procs.empty()) r.fail("has no processors in \"breakdown_ms_per_proc\"");
  if (!j["n"].is_number_integer() ||
      j["n"].get<long long>() != static_cast<long long>(procs.size()))
    r.fail(fmt::format("has n = {} but {} processors in \"breakdown_ms_per_proc\"", j["n"].dump(),
                       procs.size()));
  d.n = static_cast<int>(procs.size());
  d.per_proc = r.breakdowns("breakdown_ms_per_proc");
  const nlohmann::json& rounds = j["bytes_per_round_per_proc"];
  if (!rounds.is_array()) r.fail("has no list \"bytes_per_round_per_proc\"");
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    if (!rounds[k].is_array() || rounds[k].size() != procs.size())
      r.fail(fmt::format("bytes_per_round_per_proc[{}] is not a list of {} processors' bytes", k,
                         procs.size()));
    std::vector<std::uint64_t> bytes;
    for (const auto& x : rounds[k]) {
      if (!x.is_number()) r.fail(fmt::format("bytes_per_round_per_proc[{}] holds a non-number", k));
      if (!is_count(x))
        r.fail(fmt::format("bytes_per_round_per_proc[{}] holds {}, not a byte count", k, x.dump()));
      bytes.push_back(x.get<std::uint64_t>());
    }
    d.bytes_per_round_per_proc.push_back(std::move(bytes));
  }
  if (!j["method"].is_string()) r.fail("has no string \"method\"");
  d.method = j["method"].get<std::string>();
  if (!j["view"].is_number_integer() || j["view"].get<long long>() < 0 ||
      j["view"].get<long long>() > 1000000)
    r.fail("has no view number \"view\"");
  d.view = j["view"].get<int>();
  d.per_seed = r.breakdowns("breakdown_ms_per_seed");
  if (!is_count(j["seeds"]) || j["seeds"].get<std::uint64_t>() != d.per_seed.size() ||
      d.per_seed.empty())
    r.fail(fmt::format("has seeds = {} but {} entries in \"breakdown_ms_per_seed\"",
                       j["seeds"].dump(), d.per_seed.size()));
  d.bytes_sent_total = r.count("bytes_sent_total");
  d.bytes_counted_total = r.count("bytes_counted_total");
  d.image_max_abs_error = r.number("image_max_abs_error");
  d.nonblank_final = r.count("nonblank_final");
  d.nonblank_p0_mean = r.number("nonblank_p0_mean");
  d.wall_s = r.number("wall_s");
  if (j.contains("trace_replayed")) {
    if (!j["trace_replayed"].is_boolean()) r.fail("has no true or false \"trace_replayed\"");
    d.trace_replayed = j["trace_replayed"].get<bool>();
  }
  return d;
}

CaseDocument read_case_document(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the case file", path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: case file is not valid JSON ({})", path, e.what()));
  }
  return case_document_from_json(j, path);
}

} // namespace sortlast::app
