#pragma once
// What a scenario says must hold of its results: `[[expect]]` entries, checked by
// `sortlast check` (tools/sortlast/commands/check_command.cpp) for users' CI pipelines. Each
// entry is one kind, told by its keys:
//   bound     part = "T_all", max_ms = 40 (or min_ms), optional method and n
//             (every case that matches must hold)
//   rank      rank = ["BSLMBRC", "BSLBRC", "BS"], fastest first, at n (and part)
//   faster    faster = "BSLMBRC", than = "BS", by_at_least = 1.3, at n (and part)
//   image     image_error_max = 1e-4, optional method and n
//   bytes     bytes_sent_max = 2e6: the bytes a processor sends in the frame (mean over
//             processors and views, summed over rounds), optional method and n
//   baseline  baseline = "results/baseline.json", slower_at_most = 0.05: no part of any case
//             (or of `parts`) more than 5 % slower than in that results file
// Every entry may carry `name` (else one is made from its keys) and `tolerance`, a relative
// slack added to its bound (a bound of 40 ms with tolerance 0.05 passes up to 42 ms).
#include "tools/study/case_result.hpp"

#include <optional>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace sortlast::app {

struct Expectation {
  enum class Kind { Bound, Rank, Faster, Image, Bytes, Baseline };
  Kind kind = Kind::Bound;
  std::string name;
  int line = 0;                   // in the scenario file
  std::size_t part = kAllPart;    // breakdown part (bound, rank, faster, baseline: one or all)
  std::vector<std::size_t> parts; // baseline: the parts compared (default: all six)
  std::optional<std::string> method;
  std::optional<int> n;
  std::optional<double> max, min; // bound (ms), image, bytes
  std::vector<std::string> rank;  // fastest first
  std::string faster, than;
  double by_at_least = 1.0;
  std::string baseline; // resolved against the scenario's folder
  double slower_at_most = 0;
  double tolerance = 0;
};

// The `[[expect]]` array of a scenario's root table; bad entries throw a one-line
// std::runtime_error "FILE:LINE: expect[K].KEY: what was expected" (unknown keys, two kinds in
// one entry, a part or method name that does not exist, a negative tolerance).
std::vector<Expectation> read_expectations(const std::string& file, const toml::table& root);

struct ExpectationOutcome {
  std::string name;
  bool passed = false;
  std::string measured; // the value(s) compared, with units
  std::string bound;    // what they were held to
  std::string detail;   // why it failed, where that is more than the two above
};

// Evaluates every expectation on the cases of one run. `baseline_cases` reads a baseline file
// (a `sortlast run` results file) when an expectation names one; an expectation whose cases are
// absent from the results (a method or n the scenario does not run) fails, saying so.
std::vector<ExpectationOutcome> evaluate_expectations(const std::vector<Expectation>& expectations,
                                                      const std::vector<CaseResult>& cases);

// The cases of a results file, for a baseline (throws std::runtime_error naming the file).
std::vector<CaseResult> read_results_cases(const std::string& file);

} // namespace sortlast::app
