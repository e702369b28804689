#pragma once
// A compositing (live kernels or a recorded work trace) run as SimGrid activities with no actor:
// every processor is a small state machine that starts its next activity (an Exec on its host, a
// Comm between two hosts) from the completion of the one it waited for, as SimGrid's
// examples/cpp/dag-* run a task graph. It follows the actor path (compositing_actor.hpp,
// s4u_transport.hpp) step for step, with the same timeline arithmetic (round_driver.hpp's
// round_timing):
// - pack, then per message a post (the protocol's CPU overhead, after the message jitter), the
//   headers of the round, the data (eager at the post; rendezvous once the receiver's
//   clear-to-send has arrived and been answered), then the composite in schedule order;
// - without an [mpi] table a message flows only when both sides have posted (the receiver posts
//   its receives once its own sends are posted); with one, at the sender's post (eager
//   delivery to a permanent receiver), as on the actor path;
// - a host's noise turns into the durations of its activities, drawn in the actor's order.
// What the engine does not do for it is tracked here: dependencies are counted per message and
// per phase, because a duration depends on the date its activity starts (detours) and the order
// clear-to-sends are answered on when they arrive.
#include "compositing/schedule.hpp"
#include "sim/model/timeline.hpp"
#include "sim/simgrid/simulation.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace sortlast::sim {

// Runs one compositing on the current engine (its clock at the call is the case's time zero):
// sources[r] feeds processor r, live kernels or a recorded trace. Returns one timeline per
// processor, as the actor path does. A bad trace or schedule throws from inside the engine's
// run: the engine is unusable after that (its activities still point at the replay), so the
// process must end, as every caller's does (a case runs in a child of its own).
std::vector<ActorTimeline> run_activities(const SimulationConfig& config, const Schedule& schedule,
                                          std::vector<std::unique_ptr<WorkSource>>& sources,
                                          std::uint64_t seed);

} // namespace sortlast::sim
