#pragma once
// The figures are drawn by tools/plot.py (matplotlib): the commands that draw (plot, table2
// --png, timeline --png) find a Python that has it and run the script there.
#include <string>
#include <vector>

namespace sortlast::cli {

// $SORTLAST_PYTHON, else Debian's /usr/bin/python3 (python3-matplotlib), else python3 on PATH:
// the first that imports matplotlib. Throws std::runtime_error naming every one tried.
std::string plotting_python();
// Runs `PYTHON tools/plot.py ARGS...` (no shell). Throws ChildReported when plot.py refused
// its input (it has printed the one line), std::runtime_error when it failed otherwise.
void run_plot(const std::vector<std::string>& args);

} // namespace sortlast::cli
