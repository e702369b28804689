#include "sim/simgrid/simulation.hpp"

#include "sim/simgrid/activity_replay.hpp"
#include "sim/simgrid/compositing_actor.hpp"
#include "sim/simgrid/s4u_transport.hpp"
#include "sim/simgrid/xml_platform.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <simgrid/s4u.hpp>
#include <stdexcept>
#include <unistd.h>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

struct Simulation::EngineHolder {
  // Options SimGrid must see when the engine starts (tracing registers its callbacks then).
  explicit EngineHolder(const std::vector<std::string>& options)
      : args(make_args(options)), argc(static_cast<int>(args.size())), argv(pointers(args)),
        engine(&argc, argv.data()) {}
  static std::vector<std::string> make_args(const std::vector<std::string>& options) {
    std::vector<std::string> a{"sortlast", "--log=root.thresh:warning"};
    a.insert(a.end(), options.begin(), options.end());
    return a;
  }
  static std::vector<char*> pointers(std::vector<std::string>& a) {
    std::vector<char*> p;
    p.reserve(a.size() + 1);
    for (std::string& s : a)
      p.push_back(s.data());
    p.push_back(nullptr);
    return p;
  }
  std::vector<std::string> args;
  int argc;
  std::vector<char*> argv;
  sg4::Engine engine;
};

Simulation::Simulation(const SimulationConfig& config, int processors)
    : config_(config), processors_(processors) {
  check_network_model(config_.model);
  if (config_.processors_per_node < 1 ||
      config_.processors_per_node > config_.platform.cores_per_node)
    throw std::invalid_argument(fmt::format(
        "processors_per_node = {}: the nodes of {} have {} cores", config_.processors_per_node,
        config_.platform.name, config_.platform.cores_per_node));
  const int nodes = (processors + config_.processors_per_node - 1) / config_.processors_per_node;
  if (nodes > config_.platform.max_nodes)
    throw std::invalid_argument(fmt::format("n = {} needs {} nodes, platform {} has {}", processors,
                                            nodes, config_.platform.name,
                                            config_.platform.max_nodes));
  if (config_.model == "ns-3" && !config_.platform.topology.star())
    throw std::invalid_argument(fmt::format(
        "the ns-3 model runs the star topology only (platform {} is a {}): use CM02, LV08 or SMPI",
        config_.platform.name, config_.platform.topology.kind));
  // SimGrid 3.32's fat-tree, torus and dragonfly zones seal their links as they make them, and
  // sealing the zone seals them again: the tracer then registers a link twice and stops
  if (!config_.paje_file.empty() && !config_.platform.topology.star())
    throw std::invalid_argument(fmt::format(
        "--paje: SimGrid's tracer cannot trace the {} topology of platform {} (it registers the "
        "zone's links twice); the star only",
        config_.platform.topology.kind, config_.platform.name));
  if (!config_.paje_file.empty() && config_.replay == ReplayEngine::Activities)
    throw std::invalid_argument(
        "--paje traces SimGrid's actors: the activity replay has none (use --replay actors)");
  const EnginePrecision& prec = config_.precision;
  if (!(prec.clock_s > 0 && prec.clock_s <= 1e-6) || !(prec.sharing > 0 && prec.sharing <= 1))
    throw std::invalid_argument(fmt::format(
        "precision: surf/precision {} s must lie in (0, 1e-6], maxmin/precision {} in (0, 1]",
        prec.clock_s, prec.sharing));
  std::vector<std::string> options;
  if (!config_.paje_file.empty()) // SimGrid's tracing: every actor's states, in Paje format
    options = {"--cfg=tracing:yes", "--cfg=tracing/filename:" + config_.paje_file,
               "--cfg=tracing/actor:yes"};
  engine_ = std::make_unique<EngineHolder>(options);
  // before the platform exists: SimGrid reads them when it builds its models
  // ns-3 keeps its own clock in whole nanoseconds: below 1e-9 s SimGrid waits for ends that
  // ns-3 cannot date, detects a deadlock and crashes (seen on the reduced Table 2)
  sg4::Engine::set_config("surf/precision",
                          config_.model == "ns-3" ? std::max(prec.clock_s, 1e-9) : prec.clock_s);
  sg4::Engine::set_config("maxmin/precision", prec.sharing);
  sg4::Engine::set_config("network/model:" + config_.model);
  sg4::Engine::set_config("network/crosstraffic", config_.crosstraffic);
  // SimGrid's lazy network update (its default) disagrees with the full one by up to 6 % of a
  // case on schedules with several peers a round and no crosstraffic, and its answer depends on
  // the order flows start (docs/performance.md, "SimGrid settings"): Full unless the case is
  // one where Lazy was measured to agree
  sg4::Engine::set_config(config_.network_update == NetworkUpdate::Lazy ? "network/optim:Lazy"
                                                                        : "network/optim:Full");
  sg4::Engine::set_config("contexts/stack-size:256"); // KiB: pixels live on the heap
  if (config_.model == "SMPI") {
    if (!config_.platform.smpi_bw_factor.empty())
      sg4::Engine::set_config("smpi/bw-factor:" + config_.platform.smpi_bw_factor);
    if (!config_.platform.smpi_lat_factor.empty())
      sg4::Engine::set_config("smpi/lat-factor:" + config_.platform.smpi_lat_factor);
  }
  if (config_.model == "ns-3") {
    if (config_.processors_per_node != 1)
      throw std::invalid_argument("the ns-3 model supports one processor per node only");
    // SimGrid reads XML platforms from a file: write it beside the process, load, remove
    const std::string xml = fmt::format("/tmp/sortlast-ns3-{}.xml", static_cast<long>(::getpid()));
    { std::ofstream(xml) << cluster_xml(config_.platform, nodes); }
    engine_->engine.load_platform(xml);
    std::remove(xml.c_str());
  } else if (!config_.platform.simgrid_xml.empty()) {
    // SimGrid's loader builds it all; the hosts must be the ones the spec was made from
    const XmlPlatformFacts facts = load_xml_platform(config_.platform.simgrid_xml);
    if (facts.hosts != config_.platform.xml_file_hosts)
      throw std::runtime_error(
          fmt::format("{}: its hosts changed since it was read", config_.platform.simgrid_xml));
  } else {
    build_platform(config_.platform, nodes);
  }
}

std::string node_host_name(const PlatformSpec& platform, int node) {
  if (!platform.simgrid_xml.empty()) return platform.xml_hosts.at(static_cast<std::size_t>(node));
  return fmt::format("node-{}", node);
}

double charged_speed(const PlatformSpec& platform, const sg4::Host* host) {
  return platform.charged_speed_flops > 0 ? platform.charged_speed_flops : host->get_speed();
}

Simulation::~Simulation() = default;

NetworkUpdate network_update_for(const Schedule& schedule) {
  for (int r = 0; r < schedule.processors(); ++r)
    for (int k = 1; k <= schedule.rounds(); ++k) {
      const Round round = schedule.round(r, k);
      // one peer: at most one send and one receive, with the same processor
      if (round.sends.size() > 1 || round.receives.size() > 1 ||
          (round.sends.size() == 1 && round.receives.size() == 1 &&
           round.sends[0].to != round.receives[0].from) ||
          round.sends.size() != round.receives.size())
        return NetworkUpdate::Full;
    }
  return NetworkUpdate::Lazy;
}

NetworkUpdate network_update_for(const std::vector<const Schedule*>& schedules) {
  for (const Schedule* s : schedules)
    if (network_update_for(*s) == NetworkUpdate::Full) return NetworkUpdate::Full;
  return NetworkUpdate::Lazy;
}

std::vector<ActorTimeline> Simulation::run(const Schedule& schedule,
                                           std::vector<std::unique_ptr<WorkSource>>& sources,
                                           std::uint64_t seed) {
  if (static_cast<int>(sources.size()) != processors_ || schedule.processors() != processors_)
    throw std::invalid_argument("simulation: sources, schedule and processor count disagree");
  if (config_.replay == ReplayEngine::Activities)
    return run_activities(config_, schedule, sources, seed);
  std::vector<ActorTimeline> timelines(sources.size());
  std::vector<HostNoise> noise(sources.size());
  const double origin = sg4::Engine::get_clock();
  std::vector<sg4::ActorPtr> actors;
  for (int r = 0; r < processors_; ++r) {
    const int node = r / config_.processors_per_node;
    if (config_.noise)
      noise[static_cast<std::size_t>(r)] = HostNoise(config_.platform.noise, seed, node, r);
    // host_by_name: get_all_hosts() sorts names as text, which would scramble ranks
    sg4::Host* host = sg4::Host::by_name(node_host_name(config_.platform, node));
    actors.push_back(sg4::Actor::create(
        fmt::format("p{}", r), host,
        CompositingActor(r, schedule, *sources[static_cast<std::size_t>(r)], config_.costs,
                         charged_speed(config_.platform, host), origin, config_.platform.mpi,
                         noise[static_cast<std::size_t>(r)],
                         timelines[static_cast<std::size_t>(r)])));
  }
  // MPI-like protocol: messages to a processor flow as soon as they are posted (eager), so
  // every mailbox it receives on has it as permanent receiver, before any actor runs
  if (!config_.platform.mpi.ideal)
    for (int r = 0; r < processors_; ++r)
      for (int k = 1; k <= schedule.rounds(); ++k)
        for (const char* kind : S4uTransport::kMailboxKinds)
          S4uTransport::mailbox(kind, r, k)->set_receiver(actors[static_cast<std::size_t>(r)]);
  engine_->engine.run();
  return timelines;
}

} // namespace sortlast::sim
