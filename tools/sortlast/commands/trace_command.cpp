// `sortlast trace FILE`: a cached work trace (binary: CBOR in a checked file) as JSON, for people
// and scripts (bench/compare_traces.py): the same document the file holds.
#include "tools/sortlast/commands.hpp"

#include "tools/store/atomic_file.hpp"
#include "tools/study/trace_io.hpp"

#include <iostream>

namespace sortlast::cli {

void register_trace(CLI::App& app) {
  struct Options {
    std::string file, out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("trace", "Print a cached work trace (*.trace) as JSON");
  // no CLI::ExistingFile: a missing file is a bad file (exit 1, named by the reader)
  cmd->add_option("file", o->file, "work trace file in the cache")->required();
  cmd->add_option("--out", o->out, "JSON file (default: standard output)");
  cmd->callback([o] {
    const std::string text = app::read_trace_document(o->file).dump(1) + "\n";
    if (o->out.empty())
      std::cout << text;
    else
      app::write_atomically(o->out, [&](std::ostream& os) { os << text; });
  });
}

} // namespace sortlast::cli
