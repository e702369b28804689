// The SimGrid simulation: protocol timing against closed forms, live against replay,
// the breakdown's invariants, and configuration errors. Each simulation runs in a child.
#include "compositing/synthetic.hpp"
#include "sim/analytic/analytic_model.hpp"
#include "sim/analytic/dag_model.hpp"
#include "sim/analytic/network_bound.hpp"
#include "sim/simgrid/simulation.hpp"
#include "tests/support/fork_child.hpp"
#include "tests/support/sim_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace sortlast;
using namespace sortlast::sim;
using Catch::Matchers::Contains;
using namespace sortlast::testing;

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

TEST_CASE("a slow processor delays its partners (T_syn) and spreads, at the end it is T_fin",
          "[sim]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  cfg.crosstraffic = false; // so that an exchange takes its closed form
  // Either way the critical path is the 4 ms of packing and two exchanges, each a header and a
  // data transfer of L + S / B: every processor's five parts must add up to that makespan.
  const double L = cfg.platform.latency_s, B = cfg.platform.bandwidth_Bps;
  const double makespan = 4e-3 + 2 * ((L + 16 / B) + (L + 1000 / B));
  auto check_sums = [&](const nlohmann::json& j) {
    for (const auto& p : j)
      REQUIRE(p[0].get<double>() + p[1].get<double>() + p[2].get<double>() + p[3].get<double>() +
                  p[4].get<double>() ==
              Approx(makespan).epsilon(1e-9));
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
  for (const char* name : {"BS", "BSLMBRC", "BSLC", "BSLMBR-zlib", "BSLMBR-LZ4"}) {
    const Method& m = method_by_name(name);
    const int n = 8;
    const auto scene = random_blob_scene(96, 64, n, 11);
    const VisibilityOrder order = VisibilityOrder::uniform(3, false);
    const auto live = in_child([&] {
      const auto made =
          make_schedule(m.schedule, {96, 64, n, [&](const CompositingTree&) { return order; }});
      const Schedule& schedule = *made;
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
          stages.push_back({s.header_bytes_sent(), s.payload_bytes_sent(), s.pack.scanned,
                            s.pack.copied, s.pack.runs_encoded, s.absorb.composited,
                            s.absorb.runs_decoded, s.absorb.rows_updated, s.pack.zlib_compressed,
                            s.pack.lz4_compressed, s.absorb.zlib_decompressed,
                            s.absorb.lz4_decompressed});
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
        StageRecord rec = partner_round(r ^ (1 << (k - 1)), s[0], s[1]);
        rec.pack.scanned = s[2];
        rec.pack.copied = s[3];
        rec.pack.runs_encoded = s[4];
        rec.absorb.composited = s[5];
        rec.absorb.runs_decoded = s[6];
        rec.absorb.rows_updated = s[7];
        rec.pack.zlib_compressed = s[8];
        rec.pack.lz4_compressed = s[9];
        rec.absorb.zlib_decompressed = s[10];
        rec.absorb.lz4_decompressed = s[11];
        trace[static_cast<std::size_t>(r)].stages.push_back(rec);
      }
    const auto replayed = in_child([&] { return replay(cfg, trace, m.schedule); });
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

namespace {
void require_close(const nlohmann::json& a, const nlohmann::json& b, double rel) {
  REQUIRE(a.size() == b.size());
  for (std::size_t r = 0; r < a.size(); ++r)
    for (std::size_t i = 0; i < 6; ++i) {
      const double x = a[r][i].get<double>(), y = b[r][i].get<double>();
      INFO("processor " << r << " part " << i << ": " << x << " vs " << y);
      REQUIRE(std::fabs(x - y) <= rel * b[r][5].get<double>()); // relative to its T_all
    }
}
} // namespace

TEST_CASE("CM02 matches the closed form L + S/B over stiff and extreme ranges", "[sim][numerics]") {
  // B from 1 kb/s to 10 Tb/s, S from 1 byte to 4 GiB, latency 0 or 10 us; the TCP window bound
  // gamma / (2 L) (SimGrid's default gamma) caps the rate, and the closed form includes it.
  for (double B : {125.0, 1.25e7, 1.25e12}) // bytes/s
    for (double L : {0.0, 1e-5})
      for (std::uint64_t S : {std::uint64_t{1}, std::uint64_t{65536}, std::uint64_t{4} << 30}) {
        SimulationConfig cfg;
        cfg.platform = test_platform();
        cfg.platform.bandwidth_Bps = cfg.platform.backbone_bandwidth_Bps = B;
        cfg.platform.latency_s = L;
        cfg.crosstraffic = false;
        const auto j = in_child([&] { return replay(cfg, fixed_trace(2, 16, S)); });
        REQUIRE_FALSE(j.contains("error"));
        const Route route{L, B};
        const double expect = transfer_seconds(route, 16) + transfer_seconds(route, double(S));
        INFO("B " << B << " L " << L << " S " << S);
        const double got = j[0][2].get<double>();
        REQUIRE(std::isfinite(got));
        REQUIRE(got > 0);
        REQUIRE(got == Approx(expect).epsilon(1e-12)); // surf/precision 1e-15 s (1e-9: ~1e-6)
      }
}

TEST_CASE("1024 processors: every stage costs one exchange, T_all = s times it",
          "[sim][numerics]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.crosstraffic = false;
  const auto j = in_child([&] { return replay(cfg, fixed_trace(1024, 16, 100000)); });
  REQUIRE_FALSE(j.contains("error"));
  const Route route{cfg.platform.latency_s, cfg.platform.bandwidth_Bps};
  const double stage = transfer_seconds(route, 16) + transfer_seconds(route, 100000);
  for (const auto& p : j)
    REQUIRE(p[5].get<double>() == Approx(10 * stage).epsilon(1e-12));
}

TEST_CASE("the dag model equals CM02 without link sharing and bounds it from below otherwise",
          "[sim][dag]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  cfg.crosstraffic = false;
  for (const char* m : {"BS", "BSLMBRC"}) {
    for (int n : {2, 64}) {
      const auto trace = kernel_trace(m, n, 128, 96, 5 + static_cast<std::uint64_t>(n));
      // with one processor per node, each NIC direction carries one flow at a time
      const auto sim = in_child([&] { return replay(cfg, trace, method_by_name(m).schedule); });
      REQUIRE_FALSE(sim.contains("error"));
      INFO(m << " n " << n);
      require_close(dag_json(cfg, trace), sim, 1e-12); // (SimGrid's 1e-9 s clock: 1e-6)
    }
  }
  cfg.crosstraffic = true; // acknowledgement flows now share the reverse direction
  const auto trace = kernel_trace("BS", 8, 128, 96, 3);
  const auto sim = in_child([&] { return replay(cfg, trace); });
  const auto dag = dag_json(cfg, trace);
  for (std::size_t r = 0; r < dag.size(); ++r)
    REQUIRE(dag[r][5].get<double>() <= sim[r][5].get<double>() * (1 + 1e-9));
  REQUIRE(dag[0][5].get<double>() < sim[0][5].get<double>()); // and strictly, here
}

TEST_CASE("the dag's critical path runs from a first pack to the last absorb", "[dag]") {
  SimulationConfig cfg;
  cfg.platform = test_platform();
  cfg.costs = test_costs();
  auto trace = fixed_trace(8, 16, 1000);
  trace[5].stages[0].pack.copied = 50000; // processor 5 is slow at stage 1
  const DagResult d = dag_model(trace, cfg.platform, 1, cfg.costs);
  REQUIRE_FALSE(d.critical_path.empty());
  REQUIRE(d.critical_path.front().phase == "pack");
  REQUIRE(d.critical_path.front().rank == 5); // the delay that sets T_all
  REQUIRE(d.critical_path.back().phase == "absorb");
  REQUIRE(d.critical_path.back().end == Approx(d.t_all));
  for (std::size_t i = 1; i < d.critical_path.size(); ++i)
    REQUIRE(d.critical_path[i].start == Approx(d.critical_path[i - 1].end));
}

TEST_CASE("analytic N_all: the recurrence, and Ma's halving every three stages", "[analytic]") {
  // p = P0 (one processor holds everything): P_k = P_(k-1) (1 - 2^(k-2) P_(k-1) / p)
  REQUIRE(takeuchi_nall(1000, 1000, 2) == Approx(500));
  REQUIRE(takeuchi_nall(1000, 1000, 4) == Approx(500 + 0.5 * 1000 * 0.5));
  REQUIRE(ma_nall(1000, 8) == Approx(500 * (1 + std::pow(2, -1.0 / 3) + std::pow(2, -2.0 / 3))));
  REQUIRE(p0_block_model(4096, 64) == Approx(256));
  // Dense, fully overlapping subimages satisfy the model's assumption of uniform density:
  // BS sends half of its region at every stage, P_(k-1)/2 = A / 2^k, exactly the recurrence with
  // p = A and P_0 = A.
  const int w = 64, h = 64, n = 16;
  std::vector<Image> dense;
  for (int i = 0; i < n; ++i)
    dense.push_back(random_sparse(w, h, 1.0, 50 + static_cast<std::uint64_t>(i)));
  const InProcessResult r =
      run_in_process(method_by_name("BS"), dense, VisibilityOrder::uniform(4, true));
  double sent = 0;
  for (const auto& p : r.processors)
    for (const auto& s : p.stages)
      sent += double(s.pixels_sent()) / n;
  const double A = w * h;
  // the recurrence with p = A, P0 = A halves the non-blank pixels per region at each stage
  double pk = A, nall = 0;
  for (int k = 1; k <= 4; ++k, pk /= 2)
    nall += pk / 2;
  REQUIRE(sent == Approx(nall));
  REQUIRE(takeuchi_nall(A, A, n) == Approx(nall)); // p = A (final image), P0 = A: exact
  double payload = 0;
  for (const auto& p : r.processors)
    for (const auto& s : p.stages)
      payload += double(s.payload_bytes_sent()) / n;
  REQUIRE(payload == Approx(16 * takeuchi_nall(A, A, n))); // bytes = 16 N_all

  // Blob scenes break the uniform-density assumption: the model is off, by more than 1 %
  const auto blobs = random_blob_scene(128, 128, n, 8);
  const InProcessResult rb =
      run_in_process(method_by_name("BSLMBRC"), blobs, VisibilityOrder::uniform(4, true));
  double nonblank_sent = 0, p0 = 0;
  for (std::size_t i = 0; i < rb.processors.size(); ++i) {
    p0 += double(blobs[i].count_nonblank()) / n;
    for (const auto& st : rb.processors[i].stages)
      nonblank_sent += double(st.pack.copied) / n;
  }
  const double model = takeuchi_nall(double(rb.final_image.count_nonblank()), p0, n);
  INFO("blobs: measured " << nonblank_sent << " non-blank pixels sent per processor, model "
                          << model);
  REQUIRE(std::fabs(model / nonblank_sent - 1) > 0.01);
}

TEST_CASE("n = 1 and n = 2 through SimGrid, the dag and the analytic model, exactly",
          "[sim][dag][analytic][numerics]") {
  const SimulationConfig cfg = test_config(false);
  // n = 1: nothing to exchange, every part is zero on every path
  const auto one = kernel_trace("BSLMBRC", 1, 48, 40, 2);
  REQUIRE(one[0].stages.empty());
  const auto sim1 = in_child([&] { return replay(cfg, one); });
  REQUIRE_FALSE(sim1.contains("error"));
  REQUIRE(sim1 == nlohmann::json::array({{0.0, 0.0, 0.0, 0.0, 0.0, 0.0}}));
  REQUIRE(dag_json(cfg, one) == sim1);
  REQUIRE(takeuchi_nall(1000, 1000, 1) == 0.0);
  REQUIRE(ma_nall(1000, 1) == 0.0);
  // n = 2: one stage; the closed form is pack, header + data at L + S/B each, absorb
  for (const char* m : {"BS", "BSLMBRC", "BSLC", "BSLMBR-zlib", "BSLMBR-LZ4"}) {
    const auto two = kernel_trace(m, 2, 48, 40, 3);
    const auto sim2 = in_child([&] { return replay(cfg, two, method_by_name(m).schedule); });
    REQUIRE_FALSE(sim2.contains("error"));
    const auto dag2 = dag_json(cfg, two);
    const Route route{cfg.platform.latency_s, cfg.platform.bandwidth_Bps};
    std::vector<double> end(2);
    for (int r = 0; r < 2; ++r) {
      const StageRecord &mine = two[static_cast<std::size_t>(r)].stages[0],
                        &theirs = two[static_cast<std::size_t>(1 - r)].stages[0];
      const double pack = std::max(cfg.costs.pack_seconds(mine.pack),
                                   cfg.costs.pack_seconds(theirs.pack)); // both must be ready
      const std::uint64_t payload =
          std::max(mine.payload_bytes_sent(), theirs.payload_bytes_sent());
      end[static_cast<std::size_t>(r)] =
          pack +
          transfer_seconds(route,
                           double(std::max(mine.header_bytes_sent(), theirs.header_bytes_sent()))) +
          (payload > 0 ? transfer_seconds(route, double(payload)) : 0.0) +
          cfg.costs.absorb_seconds(mine.absorb);
    }
    const double t_all = std::max(end[0], end[1]);
    for (std::size_t r = 0; r < 2; ++r) {
      INFO(m << " processor " << r);
      const double cpy = cfg.costs.pack_seconds(two[r].stages[0].pack);
      const double cal = cfg.costs.absorb_seconds(two[r].stages[0].absorb);
      if (method_by_name(m).codec == Codec::Zlib || method_by_name(m).codec == Codec::Lz4) {
        // by hand: the codec's per-byte cost on top of the copy (send) and the over (receive)
        const WorkCounters &p = two[r].stages[0].pack, &a = two[r].stages[0].absorb;
        const bool z = method_by_name(m).codec == Codec::Zlib;
        REQUIRE((z ? p.zlib_compressed : p.lz4_compressed) == 16 * p.copied);
        REQUIRE(p.copied > 0);
        const sim::CostModel& c = cfg.costs;
        REQUIRE(cpy ==
                Approx(c.scan_per_pixel * double(p.scanned) + c.copy_per_pixel * double(p.copied) +
                       (z ? c.zlib_compress_per_byte : c.lz4_compress_per_byte) * 16.0 *
                           double(p.copied))
                    .epsilon(1e-12));
        REQUIRE(cal == Approx(c.over_per_pixel * double(a.composited) +
                              c.row_update * double(a.rows_updated) +
                              (z ? c.zlib_decompress_per_byte : c.lz4_decompress_per_byte) * 16.0 *
                                  double(a.composited))
                           .epsilon(1e-12));
        REQUIRE((z ? c.zlib_compress_per_byte : c.lz4_compress_per_byte) > 0);
      }
      // T_cal is a difference of two clock readings near t_all: ulp-level error of the clock
      for (const auto* j : {&sim2, &dag2}) {
        REQUIRE((*j)[r][0].get<double>() == Approx(cpy).epsilon(1e-15));
        REQUIRE((*j)[r][3].get<double>() == Approx(cal).epsilon(1e-15).margin(1e-15 * t_all));
        REQUIRE((*j)[r][4].get<double>() == Approx(t_all - end[r]).margin(1e-15 * t_all));
        REQUIRE((*j)[r][5].get<double>() == Approx(t_all).epsilon(1e-15));
      }
    }
  }
  // the analytic model at n = 2 sends half of P0, exactly what BS sends of a dense image
  const auto dense =
      std::vector<Image>{random_sparse(32, 16, 1.0, 1), random_sparse(32, 16, 1.0, 2)};
  const InProcessResult r =
      run_in_process(method_by_name("BS"), dense, VisibilityOrder::uniform(1, true));
  REQUIRE(double(r.processors[0].stages[0].pixels_sent()) == takeuchi_nall(512, 512, 2));
  REQUIRE(double(r.processors[1].stages[0].pixels_sent()) == ma_nall(512, 2));
}
