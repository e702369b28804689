// `sortlast sweep SWEEP.toml`: a base scenario run at every point of a grid, one JSON Lines
// record per point, resumable and shardable (`sortlast merge` joins the shards' files).
#include "tools/sortlast/commands.hpp"

#include "tools/run/process_pool.hpp"
#include "tools/run/sweep_run.hpp"
#include "tools/run/sweep_summary.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace sortlast::cli {

namespace {
struct SweepCommandOptions {
  std::string sweep, out, shard, replay;
  bool summary = false;
  app::SweepOptions run;
};

// "K/N" with 1 <= K <= N (at parse time, so misuse exits 2)
CLI::Validator shard_spec() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        int k = 0, n = 0;
        char tail = 0;
        if (std::sscanf(s.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || k < 1 || n < 1 || k > n)
          return "expected K/N with 1 <= K <= N, e.g. 2/8";
        return {};
      },
      "K/N");
}
// The sweep's machines, one line each (a swept value shows as "swept"), at most kShown of them,
// and each distinct warning once.
// A shard prints its own points' machines (point i is shard i mod N + 1).
void print_sweep_machines(const app::SweepFile& sw, int shard, int shards) {
  constexpr std::size_t kShown = 8;
  std::vector<std::string> lines, warnings;
  for (const app::SweepPoint& pt : sw.points) {
    if (static_cast<int>(pt.index % static_cast<std::size_t>(shards)) != shard - 1) continue;
    const std::string line = app::machine_line(pt.machine);
    if (std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(line);
    for (const std::string& w : pt.machine.warnings)
      if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
  }
  for (const std::string& w : warnings)
    fmt::print(stderr, "{}\n", w);
  for (std::size_t i = 0; i < std::min(lines.size(), kShown); ++i)
    fmt::print("{}\n", lines[i]);
  if (lines.size() > kShown)
    fmt::print("... and {} more machines (each point's in its record's \"machine\")\n",
               lines.size() - kShown);
}

} // namespace

void register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a scenario at every point of a sweep file; one JSON Lines record per point");
  cmd->add_option("sweep", o->sweep, "sweep file (TOML)")->required();
  cmd->add_option("--out", o->out, "results, JSON Lines (default: SWEEP's name with .jsonl, here)");
  cmd->add_flag("--resume", o->run.resume,
                "continue an interrupted sweep: keep the points already in --out");
  cmd->add_option("--shard", o->shard, "run the K-th of N disjoint parts (join with merge)")
      ->check(shard_spec());
  cmd->add_option("--jobs", o->run.jobs, "cases simulated in parallel (one process each)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--cache-dir", o->run.cache.directory, "subimage and work-trace cache")
      ->capture_default_str();
  cmd->add_flag("--quiet", o->run.quiet, "no progress on stderr");
  cmd->add_flag("--summary", o->summary,
                "then print the results as `sortlast summarize` does (the points in the file)");
  cmd->add_option("--replay", o->replay,
                  "engine: activities (SimGrid activities, no actor; the default) or actors (the "
                  "reference)")
      ->check(CLI::IsMember({"actors", "activities"}));
  cmd->callback([o] {
    if (!o->shard.empty()) std::sscanf(o->shard.c_str(), "%d/%d", &o->run.shard, &o->run.shards);
    app::SweepFile sw = app::load_sweep(o->sweep);
    if (!o->replay.empty())
      for (app::SweepPoint& pt : sw.points)
        pt.machine.replay = sim::replay_engine_by_name(o->replay);
    app::SweepOptions run = o->run;
    run.out = !o->out.empty()
                  ? o->out
                  : std::filesystem::path(o->sweep).stem().string() +
                        (run.shards > 1 ? fmt::format("-{}of{}", run.shard, run.shards) : "") +
                        ".jsonl";
    print_sweep_machines(sw, o->run.shard, o->run.shards);
    const app::SweepSummary s = app::run_sweep(sw, run);
    fmt::print("{} points run{} ({} cases), wall {:.1f} s ({:.1f} s replaying: {:.2f} ms per "
               "case), results in {}\n",
               s.points_run,
               s.points_resumed ? fmt::format(", {} kept from before", s.points_resumed) : "",
               s.cases_run, s.wall_s, s.replay_wall_s,
               s.cases_run ? 1e3 * s.replay_wall_s / double(s.cases_run) : 0.0, run.out);
    if (o->summary) fmt::print("\n{}", app::format_summary(app::summarize_sweep(run.out)));
  });
}

} // namespace sortlast::cli
