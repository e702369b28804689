// Topologies beyond the star ([topology] in a platform file): each kind's routes, latencies and
// bottlenecks against values computed by hand from its definition, one message's time on CM02,
// the loopback, and the file's errors. Every engine runs in a child (SimGrid: one per process).
#include "sim/analytic/dag_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/simgrid/simulation.hpp"
#include "tests/support/fork_child.hpp"
#include "tests/support/sim_helpers.hpp"
#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <set>
#include <simgrid/s4u.hpp>

using namespace sortlast;
using namespace sortlast::sim;
using namespace sortlast::testing;
using Catch::Matchers::Contains;
namespace sg4 = simgrid::s4u;

namespace {

const double kBw = 1e8;   // test_platform(): link bandwidth
const double kLat = 1e-5; // test_platform(): MPI latency between the two nearest hosts

PlatformSpec with_topology(TopologySpec t) {
  PlatformSpec p = test_platform();
  p.topology = std::move(t);
  p.max_nodes = p.topology.star() ? p.max_nodes : p.topology.hosts();
  if (!p.topology.star()) p.backbone = "none";
  return p;
}

SimulationConfig config_for(const PlatformSpec& p, const std::string& model = "CM02",
                            bool crosstraffic = false) {
  SimulationConfig cfg;
  cfg.platform = p;
  cfg.model = model;
  cfg.crosstraffic = crosstraffic; // acknowledgement flows would share the reverse direction
  return cfg;
}

// In a new engine with the platform built: the route from node-a to node-b ({"links": names,
// "bw": bandwidths in route order, "lat": SimGrid's route latency}) for each pair, and the
// time at which each message of `bytes` sent at 0 along `flows` (pairs sent together) arrives.
nlohmann::json probe(const PlatformSpec& p, const std::vector<std::pair<int, int>>& routes,
                     const std::vector<std::pair<int, int>>& flows, double bytes,
                     const std::string& model = "CM02", bool crosstraffic = false, int nodes = 2) {
  Simulation sim(config_for(p, model, crosstraffic), nodes); // builds the engine and platform
  nlohmann::json out;
  for (auto [a, b] : routes) {
    std::vector<sg4::Link*> links;
    double lat = 0;
    sg4::Host::by_name(fmt::format("node-{}", a))
        ->route_to(sg4::Host::by_name(fmt::format("node-{}", b)), links, &lat);
    nlohmann::json r{
        {"links", nlohmann::json::array()}, {"bw", nlohmann::json::array()}, {"lat", lat}};
    for (const sg4::Link* l : links) {
      r["links"].push_back(l->get_name());
      r["bw"].push_back(l->get_bandwidth());
    }
    out["routes"].push_back(r);
  }
  auto arrivals = std::make_shared<std::vector<double>>(flows.size(), -1.0);
  for (std::size_t i = 0; i < flows.size(); ++i) {
    sg4::Mailbox* box = sg4::Mailbox::by_name(fmt::format("flow-{}", i));
    sg4::Actor::create(fmt::format("send-{}", i),
                       sg4::Host::by_name(fmt::format("node-{}", flows[i].first)),
                       [box, bytes] { box->put(new int(1), static_cast<std::uint64_t>(bytes)); });
    sg4::Actor::create(fmt::format("recv-{}", i),
                       sg4::Host::by_name(fmt::format("node-{}", flows[i].second)),
                       [box, arrivals, i] {
                         delete box->get<int>();
                         (*arrivals)[i] = sg4::Engine::get_clock();
                       });
  }
  sg4::Engine::get_instance()->run();
  out["arrivals"] = *arrivals;
  return out;
}

void require_bandwidths(const nlohmann::json& route, const std::vector<double>& expect) {
  REQUIRE(route["bw"].size() == expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i)
    REQUIRE(route["bw"][i].get<double>() == Approx(expect[i]).epsilon(1e-12));
}

TopologySpec fat_tree(std::vector<unsigned> down, std::vector<unsigned> up) {
  TopologySpec t;
  t.kind = "fat-tree";
  t.down = std::move(down);
  t.up = std::move(up);
  t.link_count.assign(t.down.size(), 1);
  return t;
}

} // namespace

TEST_CASE("the star is built as before: NIC up, backbone, NIC down, and a loopback", "[topology]") {
  PlatformSpec p = test_platform();
  p.backbone_bandwidth_Bps = 5e7; // the backbone as bottleneck, to see it on the route
  const double B = 1e6;
  const auto j = in_child([&] { return probe(p, {{0, 1}, {1, 1}}, {{0, 1}}, B); });
  REQUIRE_FALSE(j.contains("error"));
  const auto& r = j["routes"][0];
  REQUIRE(r["links"] == nlohmann::json({"nic-0_UP", "backbone", "nic-1_DOWN"}));
  require_bandwidths(r, {kBw, 5e7, kBw});
  REQUIRE(r["lat"].get<double>() == Approx(kLat).epsilon(1e-12)); // L/2 + 0 + L/2
  REQUIRE(j["routes"][1]["links"] == nlohmann::json({"loopback-1"}));
  REQUIRE(j["arrivals"][0].get<double>() == Approx(kLat + B / 5e7).epsilon(1e-9));
}

TEST_CASE("a FATPIPE backbone that cannot bind is left out of the star's routes", "[topology]") {
  // At or above the NICs' bandwidth a FATPIPE backbone never limits a flow (each is capped
  // alone, and crosses two NICs first): the route is NIC up, NIC down.
  PlatformSpec p = test_platform();
  p.backbone = "FATPIPE";
  p.backbone_bandwidth_Bps = kBw; // equal: not a bottleneck
  const double B = 1e6;
  const auto j = in_child([&] { return probe(p, {{0, 1}}, {{0, 1}}, B); });
  REQUIRE_FALSE(j.contains("error"));
  REQUIRE(j["routes"][0]["links"] == nlohmann::json({"nic-0_UP", "nic-1_DOWN"}));
  REQUIRE(j["arrivals"][0].get<double>() == Approx(kLat + B / kBw).epsilon(1e-9));
  // a SHARED backbone at the same bandwidth is a bottleneck for flows between other pairs: kept
  p.backbone = "SHARED";
  const auto k = in_child([&] { return probe(p, {{0, 1}}, {{0, 1}}, B); });
  REQUIRE(k["routes"][0]["links"] == nlohmann::json({"nic-0_UP", "backbone", "nic-1_DOWN"}));
}

TEST_CASE("leaving a non-binding FATPIPE backbone out changes no arrival on any model",
          "[topology]") {
  // The same traffic with the backbone a hair below the NICs' bandwidth (kept in the routes,
  // still never the bottleneck) and at it (left out): two flows into node 2 sharing its NIC, a
  // third between two other nodes, a fourth through a loopback; acknowledgements on.
  PlatformSpec kept = test_platform(), dropped = test_platform();
  kept.backbone = dropped.backbone = "FATPIPE";
  kept.backbone_bandwidth_Bps = kBw * (1 - 1e-9);
  dropped.backbone_bandwidth_Bps = kBw;
  const std::vector<std::pair<int, int>> flows{{0, 2}, {1, 2}, {3, 4}, {4, 4}};
  for (const std::string model : {"CM02", "LV08", "SMPI"}) {
    CAPTURE(model);
    const auto a = in_child([&] { return probe(kept, {{0, 2}}, flows, 1e6, model, true, 5); });
    const auto b = in_child([&] { return probe(dropped, {{0, 2}}, flows, 1e6, model, true, 5); });
    REQUIRE_FALSE(a.contains("error"));
    REQUIRE_FALSE(b.contains("error"));
    REQUIRE(a["routes"][0]["links"].size() == 3);
    REQUIRE(b["routes"][0]["links"].size() == 2);
    for (std::size_t i = 0; i < flows.size(); ++i)
      REQUIRE(b["arrivals"][i].get<double>() ==
              Approx(a["arrivals"][i].get<double>()).epsilon(1e-6));
    // the shared NIC halves the two flows into node 2: later than the lone flow 3 -> 4
    REQUIRE(a["arrivals"][0].get<double>() > a["arrivals"][2].get<double>());
  }
}

TEST_CASE("fat tree: two links inside a leaf switch, four through a spine", "[topology]") {
  // down = [4, 2], up = [1, 2]: 2 leaf switches of 4 hosts (0-3, 4-7), 2 spines; every link
  // carries L / 2
  const PlatformSpec p = with_topology(fat_tree({4, 2}, {1, 2}));
  REQUIRE(p.topology.hosts() == 8);
  REQUIRE(p.topology.oversubscription(1) == 2.0); // 4 down / 2 up
  const double B = 1e6;
  const auto j = in_child([&] { return probe(p, {{0, 1}, {0, 5}, {3, 3}}, {{0, 5}}, B); });
  REQUIRE_FALSE(j.contains("error"));
  const auto& same_leaf = j["routes"][0];
  require_bandwidths(same_leaf, {kBw, kBw});
  REQUIRE(same_leaf["lat"].get<double>() == Approx(kLat).epsilon(1e-12));
  const auto& via_spine = j["routes"][1];
  require_bandwidths(via_spine, {kBw, kBw, kBw, kBw}); // up, up, down, down
  REQUIRE(via_spine["lat"].get<double>() == Approx(2 * kLat).epsilon(1e-12));
  // four distinct links: nothing traversed twice
  std::set<std::string> names;
  for (const auto& n : via_spine["links"])
    names.insert(n.get<std::string>());
  REQUIRE(names.size() == 4);
  REQUIRE(j["routes"][2]["links"] == nlohmann::json({"loopback-3"}));
  REQUIRE(j["arrivals"][0].get<double>() == Approx(2 * kLat + B / kBw).epsilon(1e-9));
}

TEST_CASE("fat tree: 4:1 oversubscription divides the leaf's up-link among its 4 senders",
          "[topology]") {
  // Hosts 0-3 send B bytes each to 4-7 at once. 1:1 (up = [1, 4], 4 spines): d-mod-k sends
  // destination d through spine d mod 4, so no link is shared: 2 L + B / bw. 4:1 (up = [1, 1],
  // one spine): the four flows share leaf 0's up-link and the spine's link down to leaf 1:
  // 2 L + B / (bw / 4).
  const double B = 1e6;
  const std::vector<std::pair<int, int>> flows{{0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (auto [up, share] : {std::pair<unsigned, double>{4, 1.0}, {1, 4.0}}) {
    const PlatformSpec p = with_topology(fat_tree({4, 2}, {1, up}));
    REQUIRE(p.topology.oversubscription(1) == share);
    const auto j = in_child([&] { return probe(p, {}, flows, B); });
    REQUIRE_FALSE(j.contains("error"));
    for (const auto& t : j["arrivals"]) {
      INFO("up = [1, " << up << "]");
      REQUIRE(t.get<double>() == Approx(2 * kLat + B / (kBw / share)).epsilon(1e-9));
    }
  }
}

TEST_CASE("torus: dimension-order routes the short way round, one link per hop", "[topology]") {
  // dimensions [4, 3]: host id = x + 4 y; every link carries L (neighbours are one link apart)
  TopologySpec t;
  t.kind = "torus";
  t.dimensions = {4, 3};
  const PlatformSpec p = with_topology(t);
  REQUIRE(p.topology.hosts() == 12);
  const double B = 1e6;
  // 0 = (0,0) -> 1 = (1,0): 1 hop; -> 3 = (3,0): 1 hop, the wrap-around;
  // -> 10 = (2,2): x 2 hops right, y 1 hop down across the wrap (2 the other way): 3 links
  const auto j = in_child([&] {
    return probe(p, {{0, 1}, {0, 3}, {0, 10}, {5, 5}}, {{0, 10}}, B);
  });
  REQUIRE_FALSE(j.contains("error"));
  require_bandwidths(j["routes"][0], {kBw});
  REQUIRE(j["routes"][0]["lat"].get<double>() == Approx(kLat).epsilon(1e-12));
  require_bandwidths(j["routes"][1], {kBw});
  require_bandwidths(j["routes"][2], {kBw, kBw, kBw});
  REQUIRE(j["routes"][2]["lat"].get<double>() == Approx(3 * kLat).epsilon(1e-12));
  REQUIRE(j["routes"][3]["links"] == nlohmann::json({"loopback-5"}));
  REQUIRE(j["arrivals"][0].get<double>() == Approx(3 * kLat + B / kBw).epsilon(1e-9));
}

TEST_CASE("dragonfly: local, black, blue, green, local links, their counts as bandwidth",
          "[topology]") {
  // 3 groups x 2 chassis x 3 routers x 2 nodes = 36 hosts, host id = ((g 2 + c) 3 + r) 2 + n;
  // blue (between groups) 2 links, black (between chassis) 3, green (between routers) 4: a
  // link of k parallel links has k x bw. Every link carries L / 2.
  TopologySpec t;
  t.kind = "dragonfly";
  t.groups = 3, t.group_links = 2;
  t.chassis = 2, t.chassis_links = 3;
  t.routers = 3, t.router_links = 4;
  t.nodes = 2;
  const PlatformSpec p = with_topology(t);
  REQUIRE(p.topology.hosts() == 36);
  const double B = 1e6;
  // 10 = (g0, c1, r2, n0) -> 27 = (g2, c0, r1, n1), minimal routing: up to router (0,1,2);
  // its blade 2 is the one linked to group 2, so black to chassis 0: (0,0,2); blue to group 2,
  // arriving at its router (2,0,0) (blade = source group 0); green to blade 1: (2,0,1); same
  // chassis, so down to the node: 5 links.
  const auto j = in_child([&] { return probe(p, {{0, 1}, {10, 27}}, {{10, 27}}, B); });
  REQUIRE_FALSE(j.contains("error"));
  require_bandwidths(j["routes"][0], {kBw, kBw}); // two nodes of one router
  REQUIRE(j["routes"][0]["lat"].get<double>() == Approx(kLat).epsilon(1e-12));
  require_bandwidths(j["routes"][1], {kBw, 3 * kBw, 2 * kBw, 4 * kBw, kBw});
  REQUIRE(j["routes"][1]["lat"].get<double>() == Approx(2.5 * kLat).epsilon(1e-12));
  REQUIRE(j["arrivals"][0].get<double>() == Approx(2.5 * kLat + B / kBw).epsilon(1e-9));
}

TEST_CASE("a topology runs the compositing actors: first hosts, loopback for two per node",
          "[topology]") {
  // 2 processors on the first two hosts of an 8-host fat tree (one leaf switch): each
  // exchange takes L + S / bw as on the star; two processors on node-0: the loopback's
  const PlatformSpec p = with_topology(fat_tree({4, 2}, {1, 2}));
  SimulationConfig cfg = config_for(p);
  const auto a = in_child([&] { return replay(cfg, fixed_trace(2, 48, 1000)); });
  REQUIRE_FALSE(a.contains("error"));
  REQUIRE(a[0][2].get<double>() == Approx((kLat + 48 / kBw) + (kLat + 1000 / kBw)).epsilon(1e-9));
  cfg.processors_per_node = 2;
  const auto b = in_child([&] { return replay(cfg, fixed_trace(2, 16, 4000)); });
  REQUIRE_FALSE(b.contains("error"));
  const double L = p.loopback_latency_s, B = p.loopback_bandwidth_Bps;
  REQUIRE(b[0][2].get<double>() == Approx((L + 16 / B) + (L + 4000 / B)).epsilon(1e-9));
  // more processors than the topology has nodes
  const auto c = in_child([&] { return replay(config_for(p), fixed_trace(16, 16, 100)); });
  REQUIRE_THAT(c.value("error", ""), Contains("n = 16 needs 16 nodes") && Contains("has 8"));
}

TEST_CASE("ns-3, the dag model and tracing refuse a topology other than the star", "[topology]") {
  const PlatformSpec p = with_topology(fat_tree({4, 2}, {1, 2}));
  SimulationConfig cfg = config_for(p);
  cfg.model = "ns-3";
  const auto j = in_child([&] { return replay(cfg, fixed_trace(2, 16, 100)); });
  REQUIRE_THAT(j.value("error", ""), Contains("ns-3 model runs the star topology only"));
  REQUIRE_THROWS_WITH(cluster_xml(p, 8), Contains("star topology only"));
  // SimGrid's tracer registers these zones' links twice: --paje is refused, not a crash
  cfg.model = "CM02";
  cfg.paje_file = "/tmp/sortlast-topology-test.paje";
  const auto k = in_child([&] { return replay(cfg, fixed_trace(2, 16, 100)); });
  REQUIRE_THAT(k.value("error", ""), Contains("--paje") && Contains("fat-tree"));
  REQUIRE_THROWS_WITH(dag_model(fixed_trace(2, 16, 100), p, 1, test_costs()),
                      Contains("dag model knows the star topology only"));
}

TEST_CASE("[topology] tables load, and their errors name file, line and key",
          "[topology][bad-input]") {
  const TempDir dir("topology");
  const std::string base =
      "[platform]\ncores_per_node = 2\nhost_speed_flops = 1e9\n[network]\n"
      "bandwidth_Bps = 1e8\nlatency_s = 1e-5\nloopback_bandwidth_Bps = 1e9\nloopback_latency_s = "
      "1e-6\n[topology]\n"; // [topology] is line 9
  auto load = [&](const std::string& name, const std::string& topology) {
    return load_platform(dir.write(name, base + topology), dir.file(""));
  };
  // the convenience: up derived from the oversubscription (16 x 1 down / 4 = 4 up)
  const PlatformSpec ft = load("ft.toml", "kind = \"fat-tree\"\ndown = [16, 4]\n"
                                          "oversubscription = 4\n");
  REQUIRE(ft.topology.up == std::vector<unsigned>{1, 4});
  REQUIRE(ft.topology.link_count == std::vector<unsigned>{1, 1});
  REQUIRE(ft.max_nodes == 64);
  REQUIRE(ft.backbone == "none");
  REQUIRE(
      load("ft2.toml", "kind = \"fat-tree\"\ndown = [8, 4]\nlink_count = [1, 2]\n").topology.up ==
      std::vector<unsigned>{1, 4}); // 8 x 1 / (1 x 2): full bisection
  REQUIRE(load("to.toml", "kind = \"torus\"\ndimensions = [4, 4, 2]\n").max_nodes == 32);
  REQUIRE(load("df.toml", "kind = \"dragonfly\"\ngroups = 2\nchassis = 2\nrouters = 3\n"
                          "nodes = 4\n")
              .max_nodes == 48);
  const PlatformSpec star = load_platform(
      dir.write("st.toml", "[platform]\nmax_nodes = 8\n" + base.substr(11) + "kind = \"star\"\n"),
      dir.file(""));
  REQUIRE(star.topology.star());
  REQUIRE(star.max_nodes == 8);
  REQUIRE(star.backbone == "FATPIPE");
  REQUIRE_THROWS_WITH(load("st2.toml", "kind = \"star\"\n"),
                      Contains("st2.toml:1: platform.max_nodes: missing")); // the star needs it

  REQUIRE_THROWS_WITH(load("k.toml", "kind = \"ring\"\n"),
                      Contains("k.toml:10: topology.kind: 'ring', expected one of star, fat-tree"));
  REQUIRE_THROWS_WITH(load("u.toml", "kind = \"torus\"\ndimensions = [4]\ndown = [2]\n"),
                      Contains("u.toml:12: topology.down: unknown key"));
  REQUIRE_THROWS_WITH(load("d.toml", "kind = \"torus\"\ndimensions = [4, 0]\n"),
                      Contains("d.toml:11: topology.dimensions: expected an array of positive "
                               "integers"));
  REQUIRE_THROWS_WITH(load("d2.toml", "kind = \"torus\"\n"),
                      Contains("d2.toml:9: topology.dimensions: missing"));
  REQUIRE_THROWS_WITH(load("f1.toml", "kind = \"fat-tree\"\ndown = [4, 2]\nup = [1]\n"),
                      Contains("f1.toml:12: topology.up: expected 2 values"));
  REQUIRE_THROWS_WITH(load("f2.toml", "kind = \"fat-tree\"\ndown = [4, 2]\nlevels = 3\n"),
                      Contains("f2.toml:12: topology.levels: expected 2, the length of down"));
  REQUIRE_THROWS_WITH(
      load("f3.toml", "kind = \"fat-tree\"\ndown = [16, 4]\nup = [1, 4]\noversubscription = 2\n"),
      Contains("f3.toml:13: topology.oversubscription: expected 4, what down, up and link_count"));
  REQUIRE_THROWS_WITH(
      load("f4.toml", "kind = \"fat-tree\"\ndown = [16, 4]\noversubscription = 3\n"),
      Contains("f4.toml:12: topology.oversubscription: expected a value that "
               "leaves every switch level a whole number of up-links"));
  REQUIRE_THROWS_WITH(load("f5.toml", "kind = \"fat-tree\"\ndown = [16]\noversubscription = 2\n"),
                      Contains("f5.toml:12: topology.oversubscription: expected 1"));
  REQUIRE_THROWS_WITH(load("g.toml", "kind = \"dragonfly\"\ngroups = 4\nchassis = 1\n"
                                     "routers = 3\nnodes = 1\n"),
                      Contains("g.toml:11: topology.groups: expected at most routers (3)"));
  REQUIRE_THROWS_WITH(load("g2.toml", "kind = \"dragonfly\"\ngroups = 2\nchassis = 1\n"
                                      "routers = 2\nnodes = 1.5\n"),
                      Contains("g2.toml:14: topology.nodes: expected a positive integer"));
  REQUIRE_THROWS_WITH(load("h.toml", "kind = \"torus\"\ndimensions = [2048, 2048]\n"),
                      Contains("h.toml:9: topology: defines 4194304 hosts, expected at most"));
  // max_nodes beside a topology must agree with it; a backbone belongs to the star alone
  const std::string with_max =
      "[platform]\nmax_nodes = 60\ncores_per_node = 2\nhost_speed_flops = 1e9\n[network]\n"
      "bandwidth_Bps = 1e8\nlatency_s = 1e-5\nbackbone = \"FATPIPE\"\nloopback_bandwidth_Bps = "
      "1e9\nloopback_latency_s = 1e-6\n[topology]\nkind = \"fat-tree\"\ndown = [16, 4]\n";
  REQUIRE_THROWS_WITH(load_platform(dir.write("m.toml", with_max), dir.file("")),
                      Contains("m.toml:2: platform.max_nodes: expected 64, the hosts of the "
                               "fat-tree topology"));
  std::string bb = with_max;
  bb.replace(bb.find("60"), 2, "64");
  REQUIRE_THROWS_WITH(load_platform(dir.write("b.toml", bb), dir.file("")),
                      Contains("b.toml:8: network.backbone: expected only with the star topology"));
}
