#pragma once
// One compositing on a simulated machine, live or replayed: the wiring between the schedule,
// the work sources, the actors and the engine. Live runs the kernels on the subimages inside
// the actors and records the work trace; replay charges a recorded trace without a pixel.
#include "compositing/sparse_image.hpp"
#include "sim/simgrid/simulation.hpp"

#include <vector>

namespace sortlast::sim {

struct LiveRun {
  std::vector<ActorTimeline> timelines;
  std::vector<ProcessorTrace> trace; // per processor: what the kernels did, round by round
  Image final_image;                 // gathered from the processors' final regions
};

// Each processor's dense subimage is made from its sparse one inside its compositor (the only
// copy); the subimages are not kept.
// `seed` draws the noise when the simulation has it on.
LiveRun run_live(Simulation& simulation, const Method& method, const Schedule& schedule,
                 const std::vector<SparseSubimage>& subimages, std::uint64_t seed = 1);
std::vector<ActorTimeline> run_replay(Simulation& simulation, const Schedule& schedule,
                                      const std::vector<ProcessorTrace>& trace,
                                      std::uint64_t seed = 1);

} // namespace sortlast::sim
