// sortlast: a discrete-event simulator of sort-last image compositing on cluster networks.
#include "tools/run/process_pool.hpp"
#include "tools/run/xml_probe.hpp"
#include "tools/sortlast/commands.hpp"
#include "tools/store/code_version.hpp"

#include <CLI/CLI.hpp>
#include <exception>
#include <fmt/format.h>
#include <string>

namespace {
int run(int argc, char** argv) {
  CLI::App app{"sortlast: simulate sort-last image compositing (binary swap, radix-k, 2-3 swap, "
               "direct send, tree) "
               "on cluster networks"};
  app.set_version_flag("--version", std::string("sortlast ") + SORTLAST_VERSION + " (" +
                                        sortlast::app::code_version() + ")");
  app.require_subcommand(1);
  sortlast::app::install_xml_platform_probe(); // run.platform = "FILE.xml"
#define SORTLAST_COMMAND(name) sortlast::cli::register_##name(app);
#include "tools/sortlast/command_list.def"
#undef SORTLAST_COMMAND

  // CLI11 reports a mistyped subcommand as "A subcommand is required"; name it instead.
  if (argc >= 2 && argv[1][0] != '-') {
    try {
      app.get_subcommand(argv[1]);
    } catch (const CLI::OptionNotFound&) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({}))
        names += (names.empty() ? "" : ", ") + sub->get_name();
      fmt::print(stderr, "sortlast: error: unknown subcommand '{}': expected one of {}\n", argv[1],
                 names);
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e); // --help, --version
    // One clear line, exit code 2, for any unknown subcommand, flag or bad value.
    fmt::print(stderr, "sortlast: error: {} (see sortlast --help)\n", e.what());
    return 2;
  } catch (const sortlast::cli::CheckFailed&) {
    return 1;
  } catch (const sortlast::cli::ChildReported&) {
    return 1;
  } catch (const sortlast::app::Interrupted& e) {
    fmt::print(stderr, "sortlast: {}\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    fmt::print(stderr, "sortlast: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
} // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "sortlast: error: {}\n", e.what());
  } catch (...) {
    fmt::print(stderr, "sortlast: error: unknown exception\n");
  }
  return 1;
}
