// Every schedule inside SimGrid: the actors run the same kernels as the in-process driver,
// their trace replays to identical timings, and the dag model stays near the simulation.
#include "compositing/synthetic.hpp"
#include "sim/analytic/dag_model.hpp"
#include "sim/simgrid/case_run.hpp"
#include "tests/support/fork_child.hpp"
#include "tests/support/sim_helpers.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

using namespace sortlast;
using namespace sortlast::sim;
using namespace sortlast::testing;

namespace {
struct Case {
  const char* schedule;
  int n;
};
const Case kCases[] = {{"directsend", 6}, {"23swap", 5},      {"23swap", 7},
                       {"radixk3x2", 6},  {"tree", 7},        {"tree", 8},
                       {"radixk4x4", 16}, {"directsend", 16}, {"bswap-block", 8}};

nlohmann::json trace_json(const std::vector<ProcessorTrace>& t) {
  nlohmann::json j = nlohmann::json::array();
  for (const ProcessorTrace& p : t)
    for (const StageRecord& s : p.stages) {
      nlohmann::json sends = nlohmann::json::array();
      for (const SendRecord& m : s.sends)
        sends.push_back({m.to, m.header_bytes, m.payload_bytes, m.pixels});
      nlohmann::json receives = nlohmann::json::array();
      for (const ReceiveRecord& m : s.receives)
        receives.push_back({m.from, m.depth == Depth::ReceivedInFront, m.replaces, m.bytes});
      j.push_back({sends, receives, s.pack.scanned, s.pack.copied, s.pack.runs_encoded,
                   s.absorb.composited, s.absorb.runs_decoded, s.absorb.rows_updated,
                   s.pack.zlib_compressed, s.pack.lz4_compressed, s.absorb.zlib_decompressed,
                   s.absorb.lz4_decompressed});
    }
  return j;
}
} // namespace

TEST_CASE("every schedule runs live in SimGrid as in process, and its trace replays identically",
          "[sim][schedules]") {
  const SimulationConfig cfg = test_config(false);
  for (const Case& c : kCases)
    for (const char* mode : {"MBR-RLE", "BR-raw", "MBR-LZ4"}) {
      const Method m = method_by_name(fmt::format("{}-{}", c.schedule, mode));
      INFO(m.name << " n " << c.n);
      const auto scene = random_blob_scene(53, 47, c.n, 31 + static_cast<std::uint64_t>(c.n));
      std::vector<SparseSubimage> sparse;
      for (const Image& im : scene)
        sparse.push_back(SparseSubimage::from_image(im));
      const InProcessResult ref = run_in_process(m, scene, rank_order(false));
      const auto live = in_child([&] {
        const auto s = make_schedule(m.schedule, {53, 47, c.n, rank_order(false)});
        Simulation sim(cfg, c.n);
        const LiveRun run = run_live(sim, m, *s, sparse);
        return nlohmann::json{{"timings", timelines_json(run.timelines)},
                              {"trace", trace_json(run.trace)},
                              {"same_image", run.final_image.pixels() == ref.final_image.pixels()}};
      });
      REQUIRE_FALSE(live.contains("error"));
      REQUIRE(live["same_image"].get<bool>());
      REQUIRE(live["trace"] == trace_json(ref.processors)); // same kernels, same work
      const auto replayed = in_child([&] { return replay(cfg, ref.processors, m.schedule); });
      REQUIRE(replayed.dump() == live["timings"].dump()); // byte-identical
      // the contention-free dag: equal or earlier (several flows at once share a NIC)
      const auto dag = dag_json(cfg, ref.processors);
      double sim_all = 0, dag_all = 0;
      for (std::size_t r = 0; r < dag.size(); ++r) {
        sim_all = std::max(sim_all, replayed[r][5].get<double>());
        dag_all = std::max(dag_all, dag[r][5].get<double>());
      }
      // one peer a round: exact (no two flows share a link). Several: the dag serialises a
      // round's bytes on the NIC after the last peer is ready, SimGrid overlaps the flows of
      // early peers and shares links between rounds' stragglers: measured 0.90 to 1.006 here
      INFO("dag / CM02 " << dag_all / sim_all);
      REQUIRE(dag_all <= sim_all * 1.01);
      REQUIRE(dag_all >= sim_all * 0.85);
      if (std::string(c.schedule).rfind("bswap", 0) == 0)
        REQUIRE(dag_all == Approx(sim_all).epsilon(1e-12));
    }
}
