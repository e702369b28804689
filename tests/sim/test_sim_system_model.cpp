// The platform's MPI protocol and system noise inside SimGrid (sim/model/system_model.hpp): closed
// forms for one exchange, and what noise may and may not change. Each simulation in a child.
#include "tests/support/fork_child.hpp"
#include "tests/support/sim_helpers.hpp"

#include <catch2/catch.hpp>

using namespace sortlast;
using namespace sortlast::sim;
using namespace sortlast::testing;

namespace {
SimulationConfig protocol_config(std::uint64_t threshold) {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.crosstraffic = false; // closed forms: no acknowledgement flows
  cfg.platform.mpi.ideal = false;
  cfg.platform.mpi.overhead_s = 2e-6;
  cfg.platform.mpi.eager_threshold_bytes = threshold;
  cfg.platform.mpi.control_bytes = 64;
  return cfg;
}

// Replays `trace` with noise drawn from `seed` (the config says whether noise is on).
nlohmann::json replay_seeded(const SimulationConfig& cfg, const std::vector<ProcessorTrace>& trace,
                             std::uint64_t seed) {
  const int n = static_cast<int>(trace.size());
  Simulation sim(cfg, n);
  auto sources = replay_sources(trace);
  return timelines_json(sim.run(*replay_schedule(n), sources, seed));
}

// Sixteen processors with uneven work, so that noise can move waits around.
std::vector<ProcessorTrace> uneven_trace() {
  auto trace = fixed_trace(16, 24, 50000);
  for (std::size_t r = 0; r < trace.size(); ++r)
    for (auto& s : trace[r].stages) {
      s.pack.copied = 2000 * (r % 5);
      s.absorb.composited = 3000 * (r % 3);
    }
  return trace;
}
} // namespace

TEST_CASE("MPI protocol: an eager exchange pays o per message and no wait", "[sim][protocol]") {
  const SimulationConfig cfg = protocol_config(1u << 20);
  const std::uint64_t header = 48, payload = 100000; // below the threshold
  const auto j = in_child([&] { return replay(cfg, fixed_trace(2, header, payload)); });
  REQUIRE_FALSE(j.contains("error"));
  const double L = cfg.platform.latency_s, B = cfg.platform.bandwidth_Bps,
               o = cfg.platform.mpi.overhead_s;
  for (const auto& p : j) {
    // header and data: o to post, L + S/B in flight, o to receive
    CHECK(p[2].get<double>() == Approx(4 * o + 2 * L + double(header + payload) / B).epsilon(1e-9));
    CHECK(p[1].get<double>() == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("MPI protocol: above the eager threshold the data waits for a clear-to-send",
          "[sim][protocol]") {
  const std::uint64_t header = 48, payload = 100000;
  const double L = test_platform().latency_s, B = test_platform().bandwidth_Bps;
  // the same exchange, once below and once above the threshold
  const auto eager =
      in_child([&] { return replay(protocol_config(payload), fixed_trace(2, header, payload)); });
  const auto rdv = in_child(
      [&] { return replay(protocol_config(payload - 1), fixed_trace(2, header, payload)); });
  REQUIRE_FALSE(eager.contains("error"));
  REQUIRE_FALSE(rdv.contains("error"));
  const double o = protocol_config(0).platform.mpi.overhead_s, c = 64;
  for (std::size_t r = 0; r < 2; ++r) {
    CHECK(eager[r][1].get<double>() == Approx(0.0).margin(1e-12));
    // the clear-to-send's flight is waited for; its post and receipt are CPU (o each)
    CHECK(rdv[r][1].get<double>() == Approx(L + c / B).epsilon(1e-9));
    CHECK(rdv[r][2].get<double>() == Approx(eager[r][2].get<double>() + 2 * o).epsilon(1e-9));
    CHECK(rdv[r][0].get<double>() == eager[r][0].get<double>()); // T_cpy untouched
  }
}

TEST_CASE("MPI protocol: the threshold changes T_syn only for messages above it",
          "[sim][protocol]") {
  // every stage's payload is 50000 B: thresholds of 50000 B and more give the same run
  const auto trace = uneven_trace();
  auto with = [&](std::uint64_t t) {
    return in_child([&] { return replay(protocol_config(t), trace); });
  };
  const auto all_eager = with(std::uint64_t{1} << 40);
  CHECK(with(50000).dump() == all_eager.dump());
  CHECK(with(1u << 20).dump() == all_eager.dump());
  const auto below = with(49999);
  REQUIRE_FALSE(below.contains("error"));
  double syn_eager = 0, syn_rdv = 0;
  for (std::size_t r = 0; r < trace.size(); ++r) {
    syn_eager += all_eager[r][1].get<double>();
    syn_rdv += below[r][1].get<double>();
  }
  CHECK(syn_rdv > syn_eager);
}

TEST_CASE("noise: off, or on with nothing to draw, gives byte-identical timings", "[sim][noise]") {
  const auto trace = uneven_trace();
  SimulationConfig off = protocol_config(16384);
  off.costs = test_costs();
  SimulationConfig zero = off;
  zero.noise = true;
  zero.platform.noise.detour_period_s = 1e-3; // detours of duration 0
  const auto a = in_child([&] { return replay_seeded(off, trace, 1); });
  const auto b = in_child([&] { return replay_seeded(zero, trace, 1); });
  const auto c = in_child([&] { return replay_seeded(off, trace, 99); }); // seeds: no effect off
  REQUIRE_FALSE(a.contains("error"));
  CHECK(a.dump() == b.dump());
  CHECK(a.dump() == c.dump());
}

TEST_CASE("noise: the same seed gives identical timings, another seed other ones, only later",
          "[sim][noise]") {
  const auto trace = uneven_trace();
  SimulationConfig cfg = protocol_config(16384);
  cfg.costs = test_costs();
  SimulationConfig noisy = cfg;
  noisy.noise = true;
  noisy.platform.noise.detour_period_s = 2e-4;
  noisy.platform.noise.detour_duration_s = 2e-5;
  noisy.platform.noise.compute_jitter = 0.05;
  noisy.platform.noise.message_jitter_s = 1e-6;
  const auto base = in_child([&] { return replay_seeded(cfg, trace, 1); });
  const auto s1 = in_child([&] { return replay_seeded(noisy, trace, 1); });
  const auto s1again = in_child([&] { return replay_seeded(noisy, trace, 1); });
  const auto s2 = in_child([&] { return replay_seeded(noisy, trace, 2); });
  REQUIRE_FALSE(s1.contains("error"));
  CHECK(s1.dump() == s1again.dump());
  CHECK(s1.dump() != s2.dump());
  // noise only steals time: every processor's compute and the whole run take longer
  double t_base = 0, t_noisy = 0;
  for (std::size_t r = 0; r < trace.size(); ++r) {
    CHECK(s1[r][0].get<double>() >= base[r][0].get<double>());
    CHECK(s1[r][3].get<double>() >= base[r][3].get<double>());
    t_base = std::max(t_base, base[r][5].get<double>());
    t_noisy = std::max(t_noisy, s1[r][5].get<double>());
  }
  CHECK(t_noisy > t_base);
}
