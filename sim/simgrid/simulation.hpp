#pragma once
// The one class that owns the SimGrid engine and its configuration (one simulation per
// process: SimGrid cannot reset an engine). It builds the platform, runs a compositing with the
// configured engine (one actor per processor, or activities with no actor) and returns what
// each processor measured.
#include "compositing/schedule.hpp"
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/precision.hpp"
#include "sim/model/replay_engine.hpp"
#include "sim/model/timeline.hpp"
#include "sim/model/work_source.hpp"

#include <memory>
#include <string>
#include <vector>

namespace simgrid::s4u {
class Host;
} // namespace simgrid::s4u

namespace sortlast::sim {

enum class NetworkUpdate { Full, Lazy };

struct SimulationConfig {
  PlatformSpec platform;
  EnginePrecision precision;
  std::string model = "CM02";  // CM02 | LV08 | SMPI
  bool crosstraffic = true;    // SimGrid's network/crosstraffic (acknowledgement flows)
  int processors_per_node = 1; // 2: both CPUs of a node, sharing its NIC
  CostModel costs;
  bool noise = false;    // the platform's [noise] on (seeded per run) or off (deterministic)
  std::string paje_file; // non-empty: SimGrid's own Paje trace of the actors (Vite, Paje)
  ReplayEngine replay = ReplayEngine::Actors; // Activities: no Paje trace (no actors)
  // SimGrid's network update: Full is the reference; Lazy (faster at scale: 0.68 s against
  // 1.0 s for a 1024-node replay) was measured to agree with it only where every processor
  // exchanges with one peer a round (network_update_for); docs/performance.md, "SimGrid
  // settings"
  NetworkUpdate network_update = NetworkUpdate::Full;
};

// The SimGrid host of a node: "node-i" on the platforms sortlast builds, the i-th host in
// natural name order on a SimGrid XML platform.
std::string node_host_name(const PlatformSpec& platform, int node);
// The flops a second of compute is on `host`: the host's own speed (so a compute takes the
// seconds the cost model says on any host), or the platform's charged_speed_flops where
// run.compute = "host-speed" asks for each host's speed to count.
double charged_speed(const PlatformSpec& platform, const simgrid::s4u::Host* host);

// Lazy where it was measured to agree with Full (every round of every processor sends to and
// receives from one and the same peer: binary swap), Full otherwise.
NetworkUpdate network_update_for(const Schedule& schedule);
// For cases that share one engine (and so its setting): Lazy only if it is for every one.
NetworkUpdate network_update_for(const std::vector<const Schedule*>& schedules);

class Simulation {
public:
  // Validates the configuration for n processors (throws std::invalid_argument before any
  // simulation starts) and creates the engine.
  Simulation(const SimulationConfig& config, int processors);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Runs one compositing: sources[r] feeds processor r. Returns one timeline per processor,
  // measured from the clock at the call (its own origin). It may be called again on the same
  // engine (cases one after another); a later case's times then lose at most one ulp of the
  // engine's clock per clock reading (docs/numerics.md).
  // `seed` draws the noise (when config.noise is on); it changes nothing otherwise.
  std::vector<ActorTimeline> run(const Schedule& schedule,
                                 std::vector<std::unique_ptr<WorkSource>>& sources,
                                 std::uint64_t seed = 1);

private:
  SimulationConfig config_;
  int processors_;
  struct EngineHolder;
  std::unique_ptr<EngineHolder> engine_;
};

} // namespace sortlast::sim
