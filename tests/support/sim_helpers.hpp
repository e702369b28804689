#pragma once
// What the simulating tests share: a small test platform and costs, synthetic and kernel work
// traces, and replaying a trace in SimGrid (call it inside testing::in_child) or in the dag.
#include "compositing/inprocess.hpp"
#include "compositing/schedules/registry.hpp"
#include "compositing/synthetic.hpp"
#include "sim/analytic/dag_model.hpp"
#include "sim/simgrid/simulation.hpp"

#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

namespace sortlast::testing {

inline sim::PlatformSpec test_platform() {
  sim::PlatformSpec p;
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

inline sim::CostModel test_costs() {
  sim::CostModel c;
  c.scan_per_pixel = 10e-9;
  c.copy_per_pixel = 40e-9;
  c.run_encode = 20e-9;
  c.over_per_pixel = 80e-9;
  c.run_decode = 20e-9;
  c.row_update = 10e-9;
  c.zlib_compress_per_byte = 12e-9;
  c.zlib_decompress_per_byte = 3e-9;
  c.lz4_compress_per_byte = 2e-9;
  c.lz4_decompress_per_byte = 0.5e-9;
  return c;
}

// The test platform and costs on CM02 (crosstraffic as given).
inline sim::SimulationConfig test_config(bool crosstraffic = true) {
  sim::SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  cfg.crosstraffic = crosstraffic;
  return cfg;
}

// A binary-swap round: one message to the partner and one back, of the same sizes.
inline StageRecord partner_round(int partner, std::uint64_t header, std::uint64_t payload) {
  StageRecord rec;
  rec.sends.push_back({partner, header, payload, 0});
  rec.receives.push_back({partner, Depth::ReceivedBehind, false, header + payload});
  return rec;
}

// A trace of n processors where each stage sends the given sizes and does no work.
inline std::vector<ProcessorTrace> fixed_trace(int n, std::uint64_t header, std::uint64_t payload) {
  std::vector<ProcessorTrace> t(static_cast<std::size_t>(n));
  const int s = binary_swap_stages(n);
  for (int r = 0; r < n; ++r)
    for (int k = 1; k <= s; ++k) {
      t[static_cast<std::size_t>(r)].stages.push_back(
          partner_round(r ^ (1 << (k - 1)), header, payload));
    }
  return t;
}

// The kernels' trace of a method on a seeded blob scene (uniform visibility, low side in front).
inline std::vector<ProcessorTrace> kernel_trace(const char* method, int n, int w, int h,
                                                std::uint64_t seed) {
  const auto scene = random_blob_scene(w, h, n, seed);
  return run_in_process(method_by_name(method), scene,
                        VisibilityOrder::uniform(binary_swap_stages(n), true))
      .processors;
}

inline nlohmann::json breakdowns_json(const std::vector<sim::Breakdown>& bs) {
  nlohmann::json j = nlohmann::json::array();
  for (const sim::Breakdown& b : bs)
    j.push_back({b.cpy, b.syn, b.com, b.cal, b.fin, b.all()});
  return j;
}

inline nlohmann::json timelines_json(const std::vector<sim::ActorTimeline>& tl) {
  return breakdowns_json(sim::breakdowns(tl));
}

inline std::vector<std::unique_ptr<sim::WorkSource>>
replay_sources(const std::vector<ProcessorTrace>& trace) {
  std::vector<std::unique_ptr<sim::WorkSource>> sources;
  for (std::size_t r = 0; r < trace.size(); ++r)
    sources.push_back(std::make_unique<sim::ReplayWork>(trace[r], static_cast<int>(r)));
  return sources;
}

// A schedule for replaying: only its peers and round count matter, not the screen.
inline std::unique_ptr<Schedule> replay_schedule(int n,
                                                 const std::string& schedule = "bswap-block") {
  return make_schedule(schedule, {64, 64, n, rank_order()});
}

// Replays a trace in a new engine: per processor [cpy, syn, com, cal, fin, all] in seconds.
inline nlohmann::json replay(const sim::SimulationConfig& cfg,
                             const std::vector<ProcessorTrace>& trace,
                             const std::string& schedule = "bswap-block") {
  const int n = static_cast<int>(trace.size());
  sim::Simulation sim(cfg, n);
  auto sources = replay_sources(trace);
  return timelines_json(sim.run(*replay_schedule(n, schedule), sources));
}

inline nlohmann::json dag_json(const sim::SimulationConfig& cfg,
                               const std::vector<ProcessorTrace>& trace) {
  return breakdowns_json(
      sim::dag_model(trace, cfg.platform, cfg.processors_per_node, cfg.costs).per_processor);
}

} // namespace sortlast::testing
