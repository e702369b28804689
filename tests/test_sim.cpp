// The SimGrid simulation: protocol timing against closed forms, live against replay,
// the breakdown's invariants, and configuration errors. Each simulation runs in a child.
#include "fork_child.hpp"
#include "simulation.hpp"
#include "synthetic.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sortlast;
using namespace sortlast::sim;
using Catch::Matchers::Contains;
using sortlast::testing::in_child;

namespace {
PlatformSpec test_platform() {
  PlatformSpec p;
  p.name = "test";
  p.max_nodes = 1024;
  p.cores_per_node = 2;
  p.host_speed_flops = 1e9;
  p.bandwidth_Bps = 1e8;
  p.latency_s = 1e-5;
  p.backbone = "FATPIPE";
  p.backbone_bandwidth_Bps = 1e8;
  p.loopback_bandwidth_Bps = 4e8;
  p.loopback_latency_s = 2e-6;
  return p;
}

CostModel test_costs() {
  CostModel c;
  c.scan_per_pixel = 10e-9;
  c.copy_per_pixel = 40e-9;
  c.run_encode = 20e-9;
  c.over_per_pixel = 80e-9;
  c.run_decode = 20e-9;
  c.row_update = 10e-9;
  return c;
}

// A trace of n processors where each stage sends the given sizes and does no work.
std::vector<ProcessorTrace> fixed_trace(int n, std::uint64_t header, std::uint64_t payload) {
  std::vector<ProcessorTrace> t(static_cast<std::size_t>(n));
  const int s = binary_swap_stages(n);
  for (int r = 0; r < n; ++r)
    for (int k = 1; k <= s; ++k) {
      StageRecord rec;
      rec.partner = r ^ (1 << (k - 1));
      rec.header_bytes_sent = header;
      rec.payload_bytes_sent = payload;
      t[static_cast<std::size_t>(r)].stages.push_back(rec);
    }
  return t;
}

nlohmann::json timelines_json(const std::vector<ActorTimeline>& tl) {
  nlohmann::json j = nlohmann::json::array();
  for (const Breakdown& b : breakdowns(tl))
    j.push_back({b.cpy, b.syn, b.com, b.cal, b.fin, b.all()});
  return j;
}

nlohmann::json replay(const SimulationConfig& cfg, const std::vector<ProcessorTrace>& trace,
                      Splitting sp = Splitting::Block) {
  const int n = static_cast<int>(trace.size());
  const BinarySwapSchedule schedule(sp, 64, 64, n,
                                    VisibilityOrder::uniform(binary_swap_stages(n), true));
  Simulation sim(cfg, n);
  std::vector<std::unique_ptr<WorkSource>> sources;
  for (const ProcessorTrace& p : trace)
    sources.push_back(std::make_unique<ReplayWork>(p));
  return timelines_json(sim.run(schedule, sources));
}
} // namespace

TEST_CASE("one exchange on CM02 takes latency + size / bandwidth, header then data", "[sim]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.model = "CM02";
  cfg.crosstraffic = false; // its acknowledgement flows would share the reverse direction
  for (std::uint64_t payload :
       {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{1000}, std::uint64_t{1} << 20}) {
    const auto j = in_child([&] { return replay(cfg, fixed_trace(2, 48, payload)); });
    REQUIRE_FALSE(j.contains("error"));
    const double L = cfg.platform.latency_s, B = cfg.platform.bandwidth_Bps;
    const double expect = (L + 48 / B) + (payload > 0 ? L + double(payload) / B : 0.0);
    for (const auto& p : j) {
      INFO("payload " << payload);
      REQUIRE(p[2].get<double>() == Approx(expect).epsilon(1e-9)); // T_com
      REQUIRE(p[1].get<double>() == Approx(0.0).margin(1e-12));    // T_syn: both ready at once
      REQUIRE(p[5].get<double>() == Approx(expect).epsilon(1e-9)); // T_all
    }
  }
}

TEST_CASE("two processors of one node exchange over its loopback", "[sim]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.crosstraffic = false;
  cfg.processors_per_node = 2;
  const auto j = in_child([&] { return replay(cfg, fixed_trace(2, 16, 4000)); });
  REQUIRE_FALSE(j.contains("error"));
  const double L = cfg.platform.loopback_latency_s, B = cfg.platform.loopback_bandwidth_Bps;
  // both directions share the one loopback link (FATPIPE: each flow still gets B)
  REQUIRE(j[0][2].get<double>() == Approx((L + 16 / B) + (L + 4000 / B)).epsilon(1e-9));
}

TEST_CASE("a slow processor delays its partners (T_syn) and spreads; at the end it is T_fin",
          "[sim]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  auto check_sums = [](const nlohmann::json& j) {
    for (const auto& p : j) {
      REQUIRE(p[0].get<double>() + p[1].get<double>() + p[2].get<double>() + p[3].get<double>() +
                  p[4].get<double>() ==
              Approx(p[5].get<double>()).epsilon(1e-12));
      REQUIRE(p[5].get<double>() == Approx(j[0][5].get<double>()).epsilon(1e-12)); // T_all equal
    }
  };
  // 4 ms of packing on processor 0 at stage 1: its partner 1 waits at stage 1, and the delay
  // spreads to 2 and 3, who wait for 0 and 1 at stage 2 (the study's spreading delays)
  auto early = fixed_trace(4, 16, 1000);
  early[0].stages[0].pack.copied = 100000;
  const auto a = in_child([&] { return replay(cfg, early); });
  REQUIRE_FALSE(a.contains("error"));
  REQUIRE(a[0][0].get<double>() == Approx(4e-3).epsilon(1e-12)); // T_cpy of processor 0
  for (int r = 1; r < 4; ++r)
    REQUIRE(a[r][1].get<double>() > 3.9e-3);
  for (int r = 0; r < 4; ++r)
    REQUIRE(a[r][4].get<double>() == Approx(0.0).margin(1e-12));
  check_sums(a);
  // the same delay at the last stage: 0's partner 2 waits (T_syn); 1 and 3 finish early (T_fin)
  auto late = fixed_trace(4, 16, 1000);
  late[0].stages[1].pack.copied = 100000;
  const auto b = in_child([&] { return replay(cfg, late); });
  REQUIRE_FALSE(b.contains("error"));
  REQUIRE(b[2][1].get<double>() > 3.9e-3);
  REQUIRE(b[1][4].get<double>() > 3.9e-3);
  REQUIRE(b[3][4].get<double>() > 3.9e-3);
  REQUIRE(b[1][1].get<double>() == Approx(0.0).margin(1e-12));
  check_sums(b);
}

TEST_CASE("live kernels and their replayed trace give identical timings", "[sim]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  for (const char* name : {"BS", "BSLMBRC", "BSLC"}) {
    const Method& m = method_by_name(name);
    const int n = 8;
    const auto scene = random_blob_scene(96, 64, n, 11);
    const VisibilityOrder order = VisibilityOrder::uniform(3, false);
    const auto live = in_child([&] {
      const BinarySwapSchedule schedule(m.splitting, 96, 64, n, order);
      std::vector<ProcessorCompositor> procs;
      std::vector<ProcessorTrace> traces(n);
      for (int r = 0; r < n; ++r) {
        procs.emplace_back(m, schedule, r, scene[static_cast<std::size_t>(r)]);
        traces[static_cast<std::size_t>(r)].prepare = procs.back().prepare();
      }
      std::vector<std::unique_ptr<WorkSource>> sources;
      for (int r = 0; r < n; ++r)
        sources.push_back(std::make_unique<LiveWork>(procs[static_cast<std::size_t>(r)],
                                                     traces[static_cast<std::size_t>(r)]));
      Simulation sim(cfg, n);
      const nlohmann::json timings = timelines_json(sim.run(schedule, sources));
      // the same kernels in process must have done the same work
      const InProcessResult ref = run_in_process(m, scene, order);
      bool same = true;
      for (int r = 0; r < n; ++r)
        for (std::size_t k = 0; k < 3; ++k) {
          const StageRecord &a = traces[static_cast<std::size_t>(r)].stages[k],
                            &b = ref.processors[static_cast<std::size_t>(r)].stages[k];
          same =
              same && a.pack == b.pack && a.absorb == b.absorb && a.bytes_sent() == b.bytes_sent();
        }
      nlohmann::json stages = nlohmann::json::array();
      for (const ProcessorTrace& t : traces)
        for (const StageRecord& s : t.stages)
          stages.push_back({s.header_bytes_sent, s.payload_bytes_sent, s.pack.scanned,
                            s.pack.copied, s.pack.runs_encoded, s.absorb.composited,
                            s.absorb.runs_decoded, s.absorb.rows_updated});
      return nlohmann::json{{"timings", timings}, {"same_as_in_process", same}, {"stages", stages}};
    });
    REQUIRE_FALSE(live.contains("error"));
    REQUIRE(live["same_as_in_process"].get<bool>());
    // rebuild the trace from what the live run recorded, replay it in another child
    std::vector<ProcessorTrace> trace(n);
    std::size_t i = 0;
    for (int r = 0; r < n; ++r)
      for (int k = 1; k <= 3; ++k, ++i) {
        const auto& s = live["stages"][i];
        StageRecord rec;
        rec.partner = r ^ (1 << (k - 1));
        rec.header_bytes_sent = s[0];
        rec.payload_bytes_sent = s[1];
        rec.pack.scanned = s[2];
        rec.pack.copied = s[3];
        rec.pack.runs_encoded = s[4];
        rec.absorb.composited = s[5];
        rec.absorb.runs_decoded = s[6];
        rec.absorb.rows_updated = s[7];
        trace[static_cast<std::size_t>(r)].stages.push_back(rec);
      }
    const auto replayed = in_child([&] { return replay(cfg, trace, m.splitting); });
    REQUIRE(replayed.dump() == live["timings"].dump()); // byte-identical
  }
}

TEST_CASE("the same case twice gives byte-identical timings", "[sim]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  cfg.model = "LV08";
  auto trace = fixed_trace(16, 24, 5000);
  for (std::size_t r = 0; r < trace.size(); ++r)
    trace[r].stages[1].pack.copied = 1000 * r;
  const auto a = in_child([&] { return replay(cfg, trace); });
  const auto b = in_child([&] { return replay(cfg, trace); });
  REQUIRE_FALSE(a.contains("error"));
  REQUIRE(a.dump() == b.dump());
}

TEST_CASE("bad simulation settings are refused before anything runs", "[sim][bad-input]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.model = "NS4";
  REQUIRE_THAT(
      in_child([&] { return replay(cfg, fixed_trace(2, 8, 8)); })["error"].get<std::string>(),
      Contains("network model 'NS4'"));
  cfg.model = "CM02";
  cfg.platform.max_nodes = 4;
  REQUIRE_THAT(
      in_child([&] { return replay(cfg, fixed_trace(8, 8, 8)); })["error"].get<std::string>(),
      Contains("n = 8 needs 8 nodes, platform test has 4"));
  cfg.processors_per_node = 3;
  REQUIRE_THAT(
      in_child([&] { return replay(cfg, fixed_trace(2, 8, 8)); })["error"].get<std::string>(),
      Contains("processors_per_node = 3"));
}
