// `sortlast merge --out FILE SHARDS...`: joins the shard files of one sweep (`sortlast sweep
// --shard K/N`) into the file an unsharded run writes.
#include "tools/sortlast/commands.hpp"

#include "tools/run/sweep_run.hpp"

#include <fmt/format.h>
#include <memory>
#include <string>
#include <vector>

namespace sortlast::cli {

void register_merge(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("merge", "Join the shard files of one sweep into one file");
  cmd->add_option("--out", *out, "the joined file (as an unsharded run writes it)")->required();
  cmd->add_option("shards", *files, "the shards' JSON Lines files")->required();
  cmd->callback([files, out] {
    app::merge_sweeps(*files, *out);
    fmt::print("merged {} shard files into {}\n", files->size(), *out);
  });
}

} // namespace sortlast::cli
