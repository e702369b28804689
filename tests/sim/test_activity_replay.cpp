// The activity replay (sim/simgrid/activity_replay.hpp) against the actor path it replaces: every
// schedule, with and without the MPI protocol (eager and rendezvous messages), with noise, with
// two processors per node. Every number of every processor's timeline (each round's start, its
// five parts, its bytes and every interval's ends) must agree within 1e-9 of the case's length.
// Each engine runs in a child of its own (SimGrid: one engine per process).
#include "compositing/synthetic.hpp"
#include "sim/simgrid/case_run.hpp"
#include "tests/support/fork_child.hpp"
#include "tests/support/sim_helpers.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <simgrid/s4u.hpp>

using namespace sortlast;
using namespace sortlast::sim;
using namespace sortlast::testing;

// a named namespace: the unity build puts this file beside test_sim_schedules.cpp
namespace activity_replay_test {
struct Case {
  const char* schedule;
  int n;
};
const Case kCases[] = {
    {"directsend", 6}, {"23swap", 7},      {"radixk3x2", 6},   {"tree", 7},
    {"radixk4x4", 16}, {"directsend", 16}, {"bswap-block", 8}, {"bswap-interleaved", 32}};

// Every number the timelines hold, processor by processor, round by round.
nlohmann::json timeline_numbers(const std::vector<ActorTimeline>& timelines) {
  nlohmann::json j = nlohmann::json::array();
  for (const ActorTimeline& a : timelines) {
    nlohmann::json p = {a.end};
    for (const StageTiming& s : a.stages) {
      p.push_back(s.start);
      p.push_back(s.cpy);
      p.push_back(s.syn);
      p.push_back(s.com);
      p.push_back(s.cal);
      p.push_back(s.bytes_sent);
      for (const Interval& i : s.intervals) {
        p.push_back(to_string(i.phase));
        p.push_back(i.begin);
        p.push_back(i.end);
      }
    }
    j.push_back(p);
  }
  return j;
}

nlohmann::json run_engine(SimulationConfig cfg, ReplayEngine engine,
                          const std::vector<ProcessorTrace>& trace, const std::string& schedule,
                          std::uint64_t seed) {
  return in_child([&] {
    cfg.replay = engine;
    const int n = static_cast<int>(trace.size());
    Simulation sim(cfg, n);
    const auto s = replay_schedule(n, schedule);
    nlohmann::json out = timeline_numbers(run_replay(sim, *s, trace, seed));
    // a second case on the same engine, as a run's other noise seeds are
    out.push_back(timeline_numbers(run_replay(sim, *s, trace, seed + 1)));
    return out;
  });
}

// The largest difference between two documents of timeline numbers, over the case's length; throws
// when their shapes or labels differ.
double largest_difference(const nlohmann::json& a, const nlohmann::json& b, double scale) {
  if (a.is_array()) {
    REQUIRE(b.is_array());
    REQUIRE(a.size() == b.size());
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      d = std::max(d, largest_difference(a[i], b[i], scale));
    return d;
  }
  if (a.is_number()) return std::abs(a.get<double>() - b.get<double>()) / scale;
  REQUIRE(a == b);
  return 0;
}

double case_length(const nlohmann::json& j) {
  double end = 0;
  for (std::size_t r = 0; r + 1 < j.size(); ++r)
    end = std::max(end, j[r][0].get<double>());
  return end;
}

SimulationConfig protocol(SimulationConfig cfg, std::uint64_t eager_threshold) {
  cfg.platform.mpi.ideal = false;
  cfg.platform.mpi.overhead_s = 3e-6;
  cfg.platform.mpi.eager_threshold_bytes = eager_threshold;
  cfg.platform.mpi.control_bytes = 64;
  return cfg;
}

SimulationConfig noisy(SimulationConfig cfg) {
  cfg.noise = true;
  cfg.platform.noise.detour_period_s = 2e-4;
  cfg.platform.noise.detour_duration_s = 2e-5;
  cfg.platform.noise.compute_jitter = 0.05;
  cfg.platform.noise.message_jitter_s = 1e-6;
  return cfg;
}

SimulationConfig model(SimulationConfig cfg, const char* network_model) {
  cfg.model = network_model;
  return cfg;
}

struct Machine {
  const char* name;
  SimulationConfig config;
};

std::vector<Machine> machines() {
  SimulationConfig two_per_node = protocol(test_config(), 4096);
  two_per_node.processors_per_node = 2;
  return {{"ideal protocol, crosstraffic", test_config(true)},
          {"ideal protocol, no crosstraffic", test_config(false)},
          {"MPI protocol, every message eager", protocol(test_config(), 1u << 30)},
          {"MPI protocol, rendezvous above 4 KiB", protocol(test_config(), 4096)},
          {"MPI protocol, every data message rendezvous", protocol(test_config(), 0)},
          {"MPI protocol and noise", noisy(protocol(test_config(), 4096))},
          {"ideal protocol and noise", noisy(test_config())},
          {"two processors per node", two_per_node},
          {"LV08, MPI protocol", model(protocol(test_config(), 4096), "LV08")},
          {"SMPI, MPI protocol", model(protocol(test_config(), 4096), "SMPI")}};
}

TEST_CASE("activity replay equals the actor replay within 1e-9 on every schedule and machine",
          "[sim][replay]") {
  for (const Case& c : kCases)
    for (const char* mode : {"MBR-RLE", "BR-raw"}) {
      const Method m = method_by_name(fmt::format("{}-{}", c.schedule, mode));
      const auto scene = random_blob_scene(61, 53, c.n, 7 + static_cast<std::uint64_t>(c.n));
      const auto trace = run_in_process(m, scene, rank_order(false)).processors;
      for (const Machine& machine : machines()) {
        INFO(m.name << " n " << c.n << ": " << machine.name);
        const auto actors = run_engine(machine.config, ReplayEngine::Actors, trace, m.schedule, 5);
        const auto activities =
            run_engine(machine.config, ReplayEngine::Activities, trace, m.schedule, 5);
        REQUIRE_FALSE(actors.contains("error"));
        REQUIRE_FALSE(activities.contains("error"));
        const double length = case_length(actors);
        REQUIRE(length > 0);
        CHECK(largest_difference(actors, activities, length) <= 1e-9);
      }
    }
}

TEST_CASE("the lazy network update is used only where it equals the full one within 1e-9",
          "[sim][replay]") {
  // where it is chosen: one peer a round (binary swap) and nowhere else
  for (const Case& c : kCases) {
    const auto s = replay_schedule(c.n, c.schedule);
    const bool one_peer = std::string(c.schedule).rfind("bswap", 0) == 0;
    INFO(c.schedule << " n " << c.n);
    CHECK((network_update_for(*s) == NetworkUpdate::Lazy) == one_peer);
  }
  // a tree at a power of two has one message a round too, but to a processor that does not
  // send back: the full update
  CHECK(network_update_for(*replay_schedule(8, "tree")) == NetworkUpdate::Full);
  CHECK(network_update_for(*replay_schedule(8, "radixk2x2x2")) == NetworkUpdate::Lazy);
  // and there it gives the full update's numbers, on both engines and every machine
  for (const char* schedule : {"bswap-block", "bswap-interleaved", "radixk2x2x2"})
    for (const int n : {8, 32}) {
      if (std::string(schedule) == "radixk2x2x2" && n != 8) continue;
      const Method m = method_by_name(fmt::format("{}-MBR-RLE", schedule));
      const auto scene = random_blob_scene(61, 53, n, 11 + static_cast<std::uint64_t>(n));
      const auto trace = run_in_process(m, scene, rank_order(false)).processors;
      for (Machine machine : machines()) {
        INFO(m.name << " n " << n << ": " << machine.name);
        const auto full = run_engine(machine.config, ReplayEngine::Activities, trace, schedule, 5);
        machine.config.network_update = NetworkUpdate::Lazy;
        for (const ReplayEngine engine : {ReplayEngine::Activities, ReplayEngine::Actors}) {
          const auto lazy = run_engine(machine.config, engine, trace, schedule, 5);
          REQUIRE_FALSE(lazy.contains("error"));
          CHECK(largest_difference(full, lazy, case_length(full)) <= 1e-9);
        }
      }
    }
}

TEST_CASE("activity engine runs the kernels live: the same image, trace and timings as the actors",
          "[sim][replay]") {
  const Method m = method_by_name("radixk4x2-MBR-RLE");
  const auto scene = random_blob_scene(47, 41, 8, 3);
  std::vector<SparseSubimage> sparse;
  sparse.reserve(scene.size());
  for (const Image& im : scene)
    sparse.push_back(SparseSubimage::from_image(im));
  const InProcessResult ref = run_in_process(m, scene, rank_order(false));
  const SimulationConfig cfg = noisy(protocol(test_config(), 2048));
  auto live = [&](ReplayEngine engine) {
    return in_child([&] {
      SimulationConfig c = cfg;
      c.replay = engine;
      Simulation sim(c, 8);
      const auto s = make_schedule(m.schedule, {47, 41, 8, rank_order(false)});
      const LiveRun run = run_live(sim, m, *s, sparse, 9);
      nlohmann::json bytes = nlohmann::json::array();
      for (const ProcessorTrace& p : run.trace)
        for (const StageRecord& r : p.stages)
          bytes.push_back({r.bytes_sent(), r.bytes_received(), r.pack.copied, r.absorb.composited});
      return nlohmann::json{{"timings", timeline_numbers(run.timelines)},
                            {"work", bytes},
                            {"same_image", run.final_image.pixels() == ref.final_image.pixels()}};
    });
  };
  const auto actors = live(ReplayEngine::Actors), activities = live(ReplayEngine::Activities);
  REQUIRE_FALSE(actors.contains("error"));
  REQUIRE_FALSE(activities.contains("error"));
  CHECK(actors["work"] == activities["work"]);
  CHECK(actors["same_image"].get<bool>());
  CHECK(activities["same_image"].get<bool>());
  CHECK(largest_difference(actors["timings"], activities["timings"],
                           case_length(actors["timings"])) <= 1e-9);
}

TEST_CASE("activity replay: a trace shorter than its schedule is refused", "[sim][replay]") {
  auto trace = fixed_trace(4, 32, 1000);
  trace[2].stages.pop_back();
  const auto j = in_child([&] {
    SimulationConfig cfg = test_config();
    cfg.replay = ReplayEngine::Activities;
    Simulation sim(cfg, 4);
    return timeline_numbers(run_replay(sim, *replay_schedule(4), trace));
  });
  REQUIRE(j.contains("error"));
  CHECK_THAT(j["error"].get<std::string>(), Catch::Contains("work trace has 1 rounds"));
}

// A run's cases of one n and method share one engine, one after another (case_runner.hpp,
// simulate_group): the last case of such a group must equal the same case alone on a fresh
// engine, whatever ran before it and on either engine.
TEST_CASE("a case run after others on one engine equals the case alone within 1e-9",
          "[sim][replay]") {
  for (const Case& c : {kCases[0], kCases[1], kCases[6], kCases[7]}) {
    const Method m = method_by_name(fmt::format("{}-MBR-RLE", c.schedule));
    std::vector<std::vector<ProcessorTrace>> views;
    for (std::uint64_t v = 0; v < 3; ++v)
      views.push_back(
          run_in_process(m, random_blob_scene(61, 53, c.n, 40 + v), rank_order(false)).processors);
    for (const Machine& machine : machines())
      for (const ReplayEngine engine : {ReplayEngine::Activities, ReplayEngine::Actors}) {
        INFO(m.name << " n " << c.n << ": " << machine.name << ", engine "
                    << (engine == ReplayEngine::Actors ? "actors" : "activities"));
        auto replay = [&](std::size_t first) {
          return in_child([&] {
            SimulationConfig cfg = machine.config;
            cfg.replay = engine;
            Simulation sim(cfg, c.n);
            const auto s = replay_schedule(c.n, m.schedule);
            nlohmann::json last;
            for (std::size_t v = first; v < views.size(); ++v)
              last = timeline_numbers(run_replay(sim, *s, views[v], 5));
            return nlohmann::json{{"clock", simgrid::s4u::Engine::get_clock()}, {"last", last}};
          });
        };
        const nlohmann::json alone = replay(2), after = replay(0);
        REQUIRE_FALSE(alone.contains("error"));
        REQUIRE_FALSE(after.contains("error"));
        // the group's engine did run the others first: its clock went further
        REQUIRE(after["clock"].get<double>() > 1.5 * alone["clock"].get<double>());
        double length = 0; // the latest processor's end
        for (const auto& processor : alone["last"])
          length = std::max(length, processor[0].get<double>());
        REQUIRE(length > 0);
        CHECK(largest_difference(alone["last"], after["last"], length) <= 1e-9);
      }
  }
}

} // namespace activity_replay_test
