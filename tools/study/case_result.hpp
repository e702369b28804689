#pragma once
// A case's results as the program holds them: one view's case document (what `sortlast case`
// writes and the simulator, the dag rung and the MPI backend all produce) and a (method, n)'s
// aggregate over its views (one entry of a results file's "cases"). JSON is only their file
// form: to_json and case_document_from_json are the one mapping (nlohmann's
// NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE where the keys are the field names). No SimGrid here.
#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortlast::app {

// The case file's schema. Schema 2 had no "seeds" or "breakdown_ms_per_seed" (no noise).
// Schema 1 (no "schema" key) had positional [cpy, syn, com, cal, fin, all] arrays and
// "bytes_per_stage_per_proc".
inline constexpr int kCaseSchema = 3;
inline constexpr const char* kBreakdownParts[] = {"cpy", "syn", "com", "cal", "fin", "all"};
inline constexpr std::size_t kBreakdownPartCount = std::size(kBreakdownParts);
inline constexpr std::size_t kAllPart = 5; // "all": the sum of the others

// The study's breakdown in milliseconds, indexed in kBreakdownParts order.
struct BreakdownMs {
  std::array<double, kBreakdownPartCount> ms{};
  double& operator[](std::size_t part) { return ms[part]; }
  double operator[](std::size_t part) const { return ms[part]; }
  double all() const { return ms[kAllPart]; }
};

// One view of one (method, n): the case file. Keys:
//   "schema": kCaseSchema, "method", "n", "view",
//   "breakdown_ms_per_proc": one {"cpy", "syn", "com", "cal", "fin", "all"} per processor (ms),
//     the mean over the seeds,
//   "seeds": S, "breakdown_ms_per_seed": S such objects, each the mean over processors,
//   "bytes_per_round_per_proc": one list per round of the schedule, holding per processor the
//     bytes it sent in that round (all its messages of the round),
//   "bytes_sent_total", "bytes_counted_total", "image_max_abs_error", "nonblank_final",
//   "nonblank_p0_mean", "trace_replayed", and "wall_s" (the only wall-clock field).
struct CaseDocument {
  std::string method;
  int n = 0;
  int view = 0;
  std::vector<BreakdownMs> per_proc;
  std::vector<BreakdownMs> per_seed;
  std::vector<std::vector<std::uint64_t>> bytes_per_round_per_proc;
  std::uint64_t bytes_sent_total = 0;
  std::uint64_t bytes_counted_total = 0; // from the kernels' counters: must equal the simulated
  double image_max_abs_error = 0;
  std::uint64_t nonblank_final = 0;
  double nonblank_p0_mean = 0;
  bool trace_replayed = false;
  double wall_s = 0;
};

// {"cpy", "syn", "com", "cal", "fin", "all"}.
void to_json(nlohmann::json& j, const BreakdownMs& b);
void from_json(const nlohmann::json& j, BreakdownMs& b);

// Per round of the schedule, the bytes the processors sent (named "stages" in results files):
// the maximum, mean and standard deviation across processors, means over the views.
struct RoundBytes {
  double bytes_max = 0, bytes_mean = 0, bytes_std = 0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RoundBytes, bytes_max, bytes_mean, bytes_std)

// A (method, n) over its views: one entry of a results file's "cases" (keys as the fields).
struct CaseResult {
  std::string method;
  int n = 0;
  std::string volume, platform, model;
  std::size_t views = 0;
  BreakdownMs breakdown_ms;     // mean over processors, then views
  BreakdownMs breakdown_ms_std; // sample standard deviation over the noise seeds
  std::size_t seeds = 1;
  std::string noise; // "on" | "off"
  std::vector<BreakdownMs> breakdown_ms_per_view;
  double t_all_spread_ms = 0; // max over views of (max - min) T_all across processors
  std::vector<RoundBytes> stages;
  bool bytes_match_counters = true;
  double nonblank_final = 0, nonblank_p0_mean = 0, image_max_abs_error = 0;
  double wall_s = 0;      // summed over the view processes
  int views_replayed = 0; // views whose work trace was replayed (the others ran the kernels)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CaseResult, method, n, volume, platform, model, views,
                                   breakdown_ms, breakdown_ms_std, seeds, noise,
                                   breakdown_ms_per_view, t_all_spread_ms, stages,
                                   bytes_match_counters, nonblank_final, nonblank_p0_mean,
                                   image_max_abs_error, wall_s, views_replayed)

// The spread of T_all across a view's processors (max - min, ms): 0 when every processor
// ends together, as the study's T_fin makes them.
double t_all_spread_ms(const CaseDocument& d);

nlohmann::json to_json(const CaseDocument& d);
nlohmann::json to_json(const CaseResult& c);

// The case document in `j`, checked: throws std::runtime_error "WHERE: case file ..." if the
// schema is not kCaseSchema or a field is missing or misshapen (`where`: the file, or the case).
CaseDocument case_document_from_json(const nlohmann::json& j, const std::string& where);
// Reads and checks a case file (errors name the file).
CaseDocument read_case_document(const std::string& path);

} // namespace sortlast::app
