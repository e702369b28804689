// `sortlast summarize SWEEP.jsonl [--csv FILE]`: a sweep's results as a table over its axes,
// with every method's T_all and rank per point, the fastest, and the crossovers.
#include "tools/sortlast/commands.hpp"

#include "tools/run/sweep_summary.hpp"
#include "tools/store/atomic_file.hpp"

#include <fmt/format.h>
#include <memory>
#include <string>

namespace sortlast::cli {

void register_summarize(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto pair = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "summarize", "A sweep's results as a table: T_all and ranks per point, crossovers");
  cmd->add_option("results", *file, "the sweep's JSON Lines (sortlast sweep --out FILE.jsonl)")
      ->required();
  cmd->add_option("--csv", *csv,
                  "also write the long form: one line per point, n and method, with the parts, "
                  "T_all and the rank");
  cmd->add_option("--pair", *pair,
                  "two methods, e.g. BSLMBR,BSLMBRC: the crossovers are where the faster of the "
                  "two changes (where RLE stops paying), not the fastest of all")
      ->delimiter(',')
      ->expected(2);
  cmd->callback([file, csv, pair] {
    const app::SweepTable table = app::summarize_sweep(*file, *pair);
    if (!csv->empty())
      app::write_atomically(*csv, [&](std::ostream& os) { os << app::summary_csv(table); });
    fmt::print("{}", app::format_summary(table));
    if (!csv->empty()) fmt::print("csv in {}\n", *csv);
  });
}

} // namespace sortlast::cli
