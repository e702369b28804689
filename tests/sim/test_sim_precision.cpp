// SimGrid's numerical precision: with the shipped calibration the contention-free dag must equal
// CM02 where no two transfers share a link, and never exceed it where they do; a case replayed
// late on a long-running engine must give the times it gives at t = 0, within the loss the
// engine's double clock implies. Each simulation runs in a forked child.
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "tests/support/fork_child.hpp"
#include "tests/support/sim_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <simgrid/s4u.hpp>

using namespace sortlast;
using namespace sortlast::sim;
using namespace sortlast::testing;

namespace {
constexpr double kSimGridDefaultClock = 1e-9; // SimGrid's own surf/precision

// The shipped Myrinet-2000 platform and calibration, with the link rates replaced by `rate`.
SimulationConfig shipped(double rate_Bps, double clock_s) {
  SimulationConfig cfg;
  cfg.platform = load_platform("myrinet2000", SORTLAST_SOURCE_DIR "/platforms");
  cfg.costs = load_calibration(cfg.platform.calibration).costs; // (a resolved path)
  cfg.platform.bandwidth_Bps = cfg.platform.backbone_bandwidth_Bps = rate_Bps;
  cfg.platform.mpi = ProtocolSpec{}; // the dag models the ideal protocol only (dag_model.hpp)
  cfg.model = "CM02";
  cfg.crosstraffic = false;
  cfg.precision.clock_s = clock_s;
  return cfg;
}

// Worst |dag - CM02| over processors and parts, relative to the processor's CM02 T_all.
double worst_relative(const nlohmann::json& dag, const nlohmann::json& sim) {
  REQUIRE(dag.size() == sim.size());
  double worst = 0;
  for (std::size_t r = 0; r < sim.size(); ++r) {
    const double all = sim[r][5].get<double>();
    REQUIRE(all > 0);
    for (std::size_t i = 0; i < 6; ++i)
      worst = std::max(worst, std::fabs(dag[r][i].get<double>() - sim[r][i].get<double>()) / all);
  }
  return worst;
}

struct Cell {
  double before = 0, after = 0; // SimGrid's default clock precision, then ours
};

// Worst relative difference per (n, link rate), over BS and BSLMBRC kernel traces.
std::map<std::pair<int, double>, Cell> dag_vs_cm02(const std::vector<int>& ns,
                                                   const std::vector<double>& rates) {
  std::map<std::pair<int, double>, Cell> table;
  for (int n : ns)
    for (const char* m : {"BS", "BSLMBRC"}) {
      const auto trace = kernel_trace(m, n, 128, 128, 17 + static_cast<std::uint64_t>(n));
      for (double rate : rates) {
        Cell& cell = table[{n, rate}];
        for (const bool ours : {false, true}) {
          const SimulationConfig cfg =
              shipped(rate, ours ? EnginePrecision{}.clock_s : kSimGridDefaultClock);
          const auto sim = in_child([&] { return replay(cfg, trace, method_by_name(m).schedule); });
          REQUIRE_FALSE(sim.contains("error"));
          double& slot = ours ? cell.after : cell.before;
          slot = std::max(slot, worst_relative(dag_json(cfg, trace), sim));
        }
      }
    }
  return table;
}

std::string table_text(const std::map<std::pair<int, double>, Cell>& table,
                       const std::vector<int>& ns, const std::vector<double>& rates) {
  std::string out = "| n |";
  for (double r : rates)
    out += fmt::format(" {:g} Gb/s: 1e-9 s -> 1e-15 s |", r * 8 / 1e9);
  out += "\n|---|";
  for (std::size_t i = 0; i < rates.size(); ++i)
    out += "---|";
  out += "\n";
  for (int n : ns) {
    out += fmt::format("| {} |", n);
    for (double r : rates) {
      const Cell& c = table.at({n, r});
      out += fmt::format(" {:.1e} -> {:.1e} |", c.before, c.after);
    }
    out += "\n";
  }
  return out;
}

void check_dag_vs_cm02(const std::vector<int>& ns, const std::vector<double>& rates,
                       const char* file) {
  const auto table = dag_vs_cm02(ns, rates);
  const std::string text = table_text(table, ns, rates);
  std::ofstream(std::string(SORTLAST_TEST_OUT "/") + file) << text;
  INFO("worst |dag - CM02| / T_all, BS and BSLMBRC, SimGrid's clock precision -> ours:\n" << text);
  double worst_before = 0;
  for (const auto& [key, cell] : table) {
    CHECK(cell.after <= 1e-9);
    worst_before = std::max(worst_before, cell.before);
  }
  // SimGrid's default precision does merge events here: the setting is what makes them equal
  CHECK(worst_before > 1e-9);
}

const std::vector<double> kRates = {1.25e8, 1.25e9, 1.25e10, 1.25e11}; // 1 Gb/s .. 1 Tb/s
} // namespace

TEST_CASE("with the shipped calibration the dag equals CM02 to 1e-9 without link sharing",
          "[sim][dag][numerics]") {
  check_dag_vs_cm02({2, 16, 128}, {1.25e8, 1.25e11}, "dag_vs_cm02_small.md");
}

TEST_CASE("dag vs CM02 with the shipped calibration, n = 2 to 1024, 1 Gb/s to 1 Tb/s",
          "[sim][dag][numerics][heavy]") {
  check_dag_vs_cm02({2, 4, 8, 16, 32, 64, 128, 256, 512, 1024}, kRates, "dag_vs_cm02.md");
}

namespace {
void check_dag_below_cm02_with_sharing(const std::vector<int>& ns,
                                       const std::vector<double>& rates) {
  int cases = 0, strictly = 0;
  for (int n : ns)
    for (double rate : rates)
      for (const bool pair_per_node : {false, true}) {
        SimulationConfig cfg = shipped(rate, EnginePrecision{}.clock_s);
        cfg.crosstraffic = !pair_per_node; // acknowledgement flows share the reverse direction
        cfg.processors_per_node = pair_per_node ? 2 : 1; // or two processors share one NIC
        const auto trace = kernel_trace("BSLMBRC", n, 128, 128, 9);
        const auto sim = in_child([&] { return replay(cfg, trace, "bswap-interleaved"); });
        REQUIRE_FALSE(sim.contains("error"));
        const auto dag = dag_json(cfg, trace);
        INFO("n " << n << ", rate " << rate << " B/s, "
                  << (pair_per_node ? "two processors per node" : "acks"));
        for (std::size_t r = 0; r < dag.size(); ++r)
          REQUIRE(dag[r][5].get<double>() <= sim[r][5].get<double>() * (1 + 1e-12)); // (rounding)
        ++cases;
        strictly += dag[0][5].get<double>() < sim[0][5].get<double>();
      }
  // sharing costs something where flows overlap (not in every case: they may not overlap)
  REQUIRE(strictly * 2 > cases);
}
} // namespace

TEST_CASE("where transfers share links the dag never exceeds CM02", "[sim][dag][numerics]") {
  check_dag_below_cm02_with_sharing({64}, {1.25e8, 1.25e11});
}

TEST_CASE("with link sharing the dag stays below CM02 for n = 4 to 1024 and 1 Gb/s to 1 Tb/s",
          "[sim][dag][numerics][heavy]") {
  check_dag_below_cm02_with_sharing({4, 16, 64, 256, 1024}, kRates);
}

namespace {
// Every stage's start and the end of each processor, then the breakdown (seconds).
nlohmann::json timeline_json(const std::vector<ActorTimeline>& tl) {
  nlohmann::json times = nlohmann::json::array();
  for (const ActorTimeline& a : tl) {
    for (const StageTiming& s : a.stages)
      times.push_back(s.start);
    times.push_back(a.end);
  }
  return {{"times", times}, {"breakdown", timelines_json(tl)}};
}

// Runs `before` `repeat` times in one engine, then `trace`; returns the last case's timeline,
// the clock at its end and the number of clock advances it took (on_time_advance).
nlohmann::json late_case(const SimulationConfig& cfg, const std::vector<ProcessorTrace>& before,
                         long repeat, const std::vector<ProcessorTrace>& trace) {
  const int n = static_cast<int>(trace.size());
  Simulation sim(cfg, n);
  const auto made = replay_schedule(n);
  const Schedule& schedule = *made;
  long advances = 0;
  simgrid::s4u::Engine::on_time_advance_cb([&](double) { ++advances; });
  for (long i = 0; i < repeat; ++i) {
    auto sources = replay_sources(before);
    sim.run(schedule, sources);
  }
  const long advances_before = advances;
  auto sources = replay_sources(trace);
  nlohmann::json j = timeline_json(sim.run(schedule, sources));
  j["clock_end"] = simgrid::s4u::Engine::get_clock();
  j["events"] = advances - advances_before;
  return j;
}

// Largest |a - b| over the flattened numbers of two timeline_json results.
double max_difference(const nlohmann::json& a, const nlohmann::json& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a["times"].size(); ++i)
    worst = std::max(worst, std::fabs(a["times"][i].get<double>() - b["times"][i].get<double>()));
  for (std::size_t r = 0; r < a["breakdown"].size(); ++r)
    for (std::size_t k = 0; k < 6; ++k)
      worst = std::max(worst, std::fabs(a["breakdown"][r][k].get<double>() -
                                        b["breakdown"][r][k].get<double>()));
  return worst;
}

std::vector<ProcessorTrace> busy_trace() {
  auto t = fixed_trace(4, 24, 3000);
  t[1].stages[0].pack.copied = 12345; // unequal work: waits (T_syn) and a T_fin
  t[2].stages[1].absorb.composited = 777;
  return t;
}
} // namespace

// label `heavy` (25 s in Release, 110 s under the sanitizers: the CI's sanitizer pass skips it,
// its Release pass runs it)
TEST_CASE("a case after 10^5 earlier cases in one engine gives its t = 0 times to 1e-12 s",
          "[sim][numerics][heavy]") {
  const SimulationConfig cfg = test_config();
  const auto trace = busy_trace();
  const auto fresh = in_child([&] { return late_case(cfg, trace, 0, trace); });
  const auto late =
      in_child([&] { return late_case(cfg, fixed_trace(4, 16, 100), 100000, trace); });
  REQUIRE_FALSE(fresh.contains("error"));
  REQUIRE_FALSE(late.contains("error"));
  const double diff = max_difference(fresh, late);
  INFO("clock at the end " << late["clock_end"].get<double>() << " s, " << late["events"]
                           << " clock advances in the case, max difference " << diff << " s");
  REQUIRE(late["clock_end"].get<double>() > 1.0); // the history really ran
  REQUIRE(diff <= 1e-12);
  REQUIRE(late["times"][0].get<double>() == 0.0); // the case's first stage starts at its origin
}

TEST_CASE("on a clock at 1e6 s a case loses at most one ulp of the clock per clock advance",
          "[sim][numerics]") {
  const SimulationConfig cfg = test_config();
  const auto trace = busy_trace();
  // one earlier case of a million seconds: processor 0 packs 2.5e13 pixels at 40 ns
  auto long_case = fixed_trace(4, 16, 100);
  long_case[0].stages[0].pack.copied = 25'000'000'000'000ULL;
  const auto fresh = in_child([&] { return late_case(cfg, trace, 0, trace); });
  const auto late = in_child([&] { return late_case(cfg, long_case, 1, trace); });
  REQUIRE_FALSE(late.contains("error"));
  const double t_end = late["clock_end"].get<double>();
  REQUIRE(t_end > 1e6);
  const double ulp = std::nextafter(t_end, 2 * t_end) - t_end;
  const double bound = late["events"].get<double>() * ulp;
  const double diff = max_difference(fresh, late);
  const double t_all = fresh["breakdown"][0][5].get<double>();
  INFO("clock " << t_end << " s, ulp " << ulp << " s, " << late["events"]
                << " clock advances: difference " << diff << " s (" << diff / t_all
                << " of T_all), bound " << bound << " s");
  REQUIRE(diff <= bound);
  REQUIRE(diff > 0); // the loss is real at this clock, and within the bound
}
