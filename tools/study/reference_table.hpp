#pragma once
// A published breakdown table (e.g. the study's Table 2) kept as data in the repository.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortlast::app {

struct ReferenceRow {
  double cpy = 0, syn = 0, com = 0, cal = 0, fin = 0, all = 0; // ms
  double part(const std::string& name) const;
  double& part(const std::string& name);
};

struct ReferenceTable {
  std::string file;
  std::string scenario; // resolved path of the scenario reproducing the set-up
  int n = 0;
  std::uint32_t n_line = 0;       // where the file gives n (0: not from a TOML file)
  std::vector<std::string> order; // row names in file order
  std::map<std::string, ReferenceRow> rows;
  // measured tables: cases left out of the rows (byte-codec methods: the fit has no parameters
  // for their costs, which stay the priors')
  std::vector<std::string> skipped;
  int views = 0; // measured tables: the views every case was averaged over (0: the scenario's)
};

// Throws std::runtime_error naming file, line and key.
ReferenceTable load_reference(const std::string& file);

// Throws std::runtime_error naming the reference's file, line and n unless the scenario runs
// the reference's n (a table for another scenario would compare unlike cases).
void check_reference_scenario(const ReferenceTable& ref, const std::vector<int>& scenario_n,
                              const std::string& scenario);

// A measured table: the results file of `sortlast run` or of build/sortlast-mpi (a real
// machine's breakdown), one row per case (method), all at one n. Its scenario is the one the
// results name, resolved against the working directory (where the run started) and then
// against the results file's directory. Cases of byte-codec methods go to `skipped`. Throws
// std::runtime_error naming the file and key.
ReferenceTable reference_from_results(const std::string& file);
// A results file of `sortlast run` or sortlast-mpi, read and checked as far as both readers of
// it need: a JSON object with "scenario" and a non-empty "cases" array (std::runtime_error
// "FILE: ..." otherwise). reference_from_results and the baseline expectations read through it.
nlohmann::json load_results_json(const std::string& file);

} // namespace sortlast::app
