#include "sim/simgrid/case_run.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

LiveRun run_live(Simulation& simulation, const Method& method, const Schedule& schedule,
                 const std::vector<SparseSubimage>& subimages, std::uint64_t seed) {
  const int n = schedule.processors();
  if (static_cast<int>(subimages.size()) != n)
    throw std::invalid_argument(
        fmt::format("live run: {} subimages for {} processors", subimages.size(), n));
  LiveRun out;
  out.trace.resize(static_cast<std::size_t>(n));
  std::vector<ProcessorCompositor> compositors;
  compositors.reserve(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    compositors.emplace_back(method, schedule, r, subimages[static_cast<std::size_t>(r)]);
    ProcessorTrace& t = out.trace[static_cast<std::size_t>(r)];
    t.prepare = compositors.back().prepare();
    t.final_region = compositors.back().owned();
  }
  std::vector<std::unique_ptr<WorkSource>> sources;
  sources.reserve(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r)
    sources.push_back(std::make_unique<LiveWork>(compositors[static_cast<std::size_t>(r)],
                                                 out.trace[static_cast<std::size_t>(r)]));
  out.timelines = simulation.run(schedule, sources, seed);
  out.final_image = gather(compositors);
  return out;
}

std::vector<ActorTimeline> run_replay(Simulation& simulation, const Schedule& schedule,
                                      const std::vector<ProcessorTrace>& trace,
                                      std::uint64_t seed) {
  std::vector<std::unique_ptr<WorkSource>> sources;
  for (std::size_t r = 0; r < trace.size(); ++r)
    sources.push_back(std::make_unique<ReplayWork>(trace[r], static_cast<int>(r)));
  return simulation.run(schedule, sources, seed);
}

} // namespace sortlast::sim
