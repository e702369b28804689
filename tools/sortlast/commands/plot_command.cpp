// `sortlast plot KIND FILE [--png OUT] [...]`: tools/plot.py's figures, drawn by a Python that
// has matplotlib (python_plot.hpp), from any directory.
#include "tools/sortlast/commands.hpp"
#include "tools/sortlast/python_plot.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <string>
#include <vector>

namespace sortlast::cli {

void register_plot(CLI::App& app) {
  static const std::vector<std::string> kinds{"table2", "breakdown", "fig9",
                                              "fig11",  "accuracy",  "crossover",
                                              "fig8",   "sparsity",  "timeline"};
  CLI::App* cmd = app.add_subcommand(
      "plot", fmt::format("Draw a figure: sortlast plot KIND FILE --png OUT.png [plot.py's "
                          "options]; KIND is one of {}",
                          fmt::join(kinds, ", ")));
  cmd->prefix_command(); // everything after `plot` is plot.py's: KIND, files and its flags
  cmd->callback([cmd] {
    const std::vector<std::string> args = cmd->remaining();
    if (args.empty() || std::find(kinds.begin(), kinds.end(), args[0]) == kinds.end())
      throw CLI::ValidationError("KIND", fmt::format("expected one of {}{}", fmt::join(kinds, ", "),
                                                     args.empty() ? "" : ", got " + args[0]));
    run_plot(args);
  });
}

} // namespace sortlast::cli
