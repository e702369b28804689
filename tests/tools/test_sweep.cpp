// Sweeps: the file's grid and points expand in a documented order, bad grids fail before
// anything runs (naming file, line and key), an interrupted sweep resumes to the file an
// uninterrupted one writes, shards merge to it, and forked cases equal per-process ones.
#include "tests/support/json_fields.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/run/sweep_file.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using sortlast::app::load_sweep;
using sortlast::app::ScenarioError;
using sortlast::testing::read_text;
using sortlast::testing::TempDir;
using sortlast::testing::without_keys;

namespace {
const std::string kBase = std::string(SORTLAST_SOURCE_DIR) + "/tests/data/small_belly.toml";

std::string sweep_text(const std::string& body) {
  return fmt::format("[sweep]\nscenario = \"{}\"\n{}", kBase, body);
}

// The JSON documents of a file (one per line for JSON Lines), without wall-clock fields.
nlohmann::json without_wall(nlohmann::json j) {
  return without_keys(std::move(j), {"wall_s"});
}
std::vector<nlohmann::json> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> out;
  for (std::string l; std::getline(in, l);)
    out.push_back(without_wall(nlohmann::json::parse(l)));
  return out;
}
std::size_t line_count(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);)
    ++n;
  return n;
}
nlohmann::json doc_of(const std::string& path) {
  std::ifstream in(path);
  return without_wall(nlohmann::json::parse(in));
}
int run(const std::string& args, const std::string& log) {
  const int status =
      std::system(fmt::format("{} {} > {} 2>&1", SORTLAST_PROGRAM, args, log).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
// Starts `sortlast sweep SWEEP --out OUT --jobs 1` and sends it `sig` (the sweep's process only)
// once OUT holds its header and two records; returns the wait status.
int interrupt_sweep(const std::string& sweep, const std::string& out, const std::string& cache,
                    int sig) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl(SORTLAST_PROGRAM, SORTLAST_PROGRAM, "sweep", sweep.c_str(), "--out", out.c_str(),
            "--jobs", "1", "--quiet", "--cache-dir", cache.c_str(), nullptr);
    ::_exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (line_count(out) < 3 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}
std::string sweep_error(const std::string& file) {
  try {
    load_sweep(file);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}
} // namespace

TEST_CASE("sweep grid: cross product in the order written, ranges, tied keys, points", "[sweep]") {
  const TempDir dir("sweep-grid");
  const std::string file = dir.write(
      "s.toml", sweep_text("[grid]\n"
                           "\"network.latency_s\" = [1e-6, 1e-4]\n"
                           "\"network.bandwidth_Bps,network.backbone_bandwidth_Bps\" = "
                           "{ from = 1e7, to = 1e9, points = 3, scale = \"log\" }\n"
                           "method = [\"BS\", \"BSLMBRC\"]\n"
                           "[[point]]\nmethod = \"BSLC\"\n\"costs.scan_per_pixel\" = 5e-8\n"));
  const auto sw = load_sweep(file);
  REQUIRE(sw.points.size() == 2 * 3 * 2 + 1);
  // the first key varies slowest, the last fastest
  CHECK(sw.points[0].values["network.latency_s"] == 1e-6);
  CHECK(sw.points[0].values["method"] == "BS");
  CHECK(sw.points[1].values["method"] == "BSLMBRC");
  CHECK(sw.points[2].values["network.bandwidth_Bps"] == 1e8); // exactly: 12 digits
  CHECK(sw.points[6].values["network.latency_s"] == 1e-4);
  for (const auto& p : sw.points) {
    if (p.index == 12) break;
    // tied keys share each value; the point's values reach the machine (over the
    // calibration's network override) and the method list
    CHECK(p.values["network.bandwidth_Bps"] == p.values["network.backbone_bandwidth_Bps"]);
    CHECK(p.machine.platform.bandwidth_Bps == p.values["network.bandwidth_Bps"].get<double>());
    CHECK(p.machine.platform.backbone_bandwidth_Bps ==
          p.values["network.bandwidth_Bps"].get<double>());
    CHECK(p.machine.platform.latency_s == p.values["network.latency_s"].get<double>());
    REQUIRE(p.scenario.run.methods.size() == 1);
    CHECK(p.scenario.run.methods[0] == p.values["method"].get<std::string>());
  }
  const auto& last = sw.points.back();
  CHECK(last.scenario.run.methods == std::vector<std::string>{"BSLC"});
  CHECK(last.machine.calibration.costs.scan_per_pixel == 5e-8);
  CHECK(sw.points[0].machine.calibration.costs.scan_per_pixel != 5e-8);
  // zip takes the i-th values together
  const auto zip = load_sweep(dir.write(
      "z.toml", sweep_text("combine = \"zip\"\n[grid]\nn = [2, 4, 8]\nviews = [1, 2, 3]\n")));
  REQUIRE(zip.points.size() == 3);
  CHECK(zip.points[2].scenario.run.n == std::vector<int>{8});
  CHECK(zip.points[2].scenario.scene.sweep.views == 3);
}

TEST_CASE("sweep: a list as a point's n or method runs that list at the point", "[sweep]") {
  const TempDir dir("sweep-lists");
  // n = [[2, 4], [8]]: the first point runs n = 2 and 4, the second n = 8 (once refused as
  // "run.n: expected a list of processor counts")
  const auto sw = load_sweep(dir.write(
      "l.toml", sweep_text("[grid]\nn = [[2, 4], [8]]\nmethod = [[\"BS\", \"BSLC\"]]\n")));
  REQUIRE(sw.points.size() == 2);
  CHECK(sw.points[0].scenario.run.n == std::vector<int>{2, 4});
  CHECK(sw.points[1].scenario.run.n == std::vector<int>{8});
  CHECK(sw.points[0].scenario.run.methods == std::vector<std::string>{"BS", "BSLC"});
}

TEST_CASE("bad sweep files fail before anything runs, naming file, line and key", "[sweep]") {
  const TempDir dir("sweep-bad");
  auto bad = [&](const std::string& body) {
    return sweep_error(dir.write("bad.toml", sweep_text(body)));
  };
  const std::string f = dir.file("bad.toml");
  CHECK_THAT(bad("[grid]\n\"network.bandwidth_Bps\" = [1e9]\nbogus = [1]\n"),
             Catch::StartsWith(f + ":5: grid.\"bogus\": unknown key"));
  // a platform key the platform file does not know (a typo), found when it is applied
  CHECK_THAT(bad("[grid]\n\"network.bandwith_Bps\" = [1e9]\n"),
             Catch::StartsWith(f + ":4: grid.\"network.bandwith_Bps\": point 0") &&
                 Catch::Contains("unknown key"));
  CHECK_THAT(bad("[grid]\nmethod = []\n"),
             Catch::StartsWith(f + ":4: grid.\"method\": empty list"));
  // an impossible combination: binary swap cannot run 12 processors
  CHECK_THAT(bad("[grid]\nn = [8, 12]\nmethod = [\"BS\"]\n"),
             Catch::StartsWith(f + ":5: grid.\"method\": point 1") && Catch::Contains("n = 12"));
  CHECK_THAT(bad("[grid]\n\"network.bandwidth_Bps\" = [1e9, -1]\n"),
             Catch::StartsWith(f + ":4: grid.\"network.bandwidth_Bps\": point 1") &&
                 Catch::Contains("positive"));
  CHECK_THAT(bad("combine = \"zip\"\n[grid]\nn = [2, 4]\nviews = [1]\n"),
             Catch::StartsWith(f + ":6: grid.\"views\": 1 values"));
  CHECK_THAT(bad("[grid]\n\"costs.no_such\" = [1e-9]\n"),
             Catch::StartsWith(f + ":4: grid.\"costs.no_such\": unknown cost constant"));
  CHECK_THAT(bad("[[point]]\nn = [2, 4]\n"),
             Catch::StartsWith(f + ":4: point[0].\"n\": expected one value"));
  CHECK_THAT(bad(""), Catch::Contains("nothing to vary"));
  CHECK_THAT(bad("[grid]\n\"network.latency_s\" = [1e-6]\n"
                 "\"network.bandwidth_Bps,network.latency_s\" = [1e9]\n"),
             Catch::StartsWith(f + ":5: grid.\"network.bandwidth_Bps,network.latency_s\": "
                                   "\"network.latency_s\" is varied twice"));
  CHECK_THAT(bad("[[point]]\n"), Catch::StartsWith(f + ":3: point[0]: an empty point"));
  // every cost constant can be swept, the codecs' unfitted ones too
  CHECK(bad("[grid]\n\"costs.lz4_compress_per_byte\" = [1e-9]\n") == "(no error)");
  CHECK_THAT(bad("[grid]\nn = { from = 1, to = 4 }\n"), Catch::Contains("points"));
}

TEST_CASE("an interrupted sweep resumes to the file an uninterrupted run writes, and shards merge "
          "to it",
          "[sweep]") {
  const TempDir dir("sweep-resume");
  const std::string sweep = dir.write(
      "s.toml", sweep_text("[grid]\n\"network.latency_s\" = { from = 1e-6, to = 1e-3, points = "
                           "10, scale = \"log\" }\nmethod = [\"BS\", \"BSLMBRC\"]\n"));
  const std::string cache = "--cache-dir " + dir.file("cache");
  const std::string full = dir.file("full.jsonl");
  REQUIRE(run(fmt::format("sweep {} --out {} --jobs 2 {}", sweep, full, cache), full + ".log") ==
          0);
  const auto expected = lines_of(full);
  REQUIRE(expected.size() == 21); // the header and 20 points, in point order
  for (std::size_t i = 1; i < expected.size(); ++i)
    REQUIRE(expected[i]["point"] == i - 1);
  // the swept values reach the simulation: T_all grows with the latency, method by method
  for (std::size_t i = 3; i < expected.size(); ++i)
    CHECK(expected[i].at("cases").at(0).at("breakdown_ms").at("all").get<double>() >
          expected[i - 2].at("cases").at(0).at("breakdown_ms").at("all").get<double>());

  // kill -9 once some points are written; the finished ones survive, --resume does the rest
  const std::string cut = dir.file("cut.jsonl");
  const int status = interrupt_sweep(sweep, cut, dir.file("cache"), SIGKILL);
  REQUIRE(WIFSIGNALED(status));
  const std::size_t kept = line_count(cut);
  INFO("lines when killed: " << kept);
  REQUIRE(kept >= 3);
  REQUIRE(kept < 21); // killed before the end (otherwise the test proves nothing)
  REQUIRE(run(fmt::format("sweep {} --out {} --resume --jobs 2 {}", sweep, cut, cache),
              cut + ".log") == 0);
  CHECK_THAT(read_text(cut + ".log"), Catch::Contains("kept from before"));
  CHECK(lines_of(cut) == expected);

  // two shards, merged: the same file
  const std::string a = dir.file("a.jsonl"), b = dir.file("b.jsonl"), m = dir.file("m.jsonl");
  REQUIRE(run(fmt::format("sweep {} --out {} --shard 1/2 {}", sweep, a, cache), a + ".log") == 0);
  REQUIRE(run(fmt::format("sweep {} --out {} --shard 2/2 {}", sweep, b, cache), b + ".log") == 0);
  CHECK(line_count(a) == 11);
  REQUIRE(run(fmt::format("merge --out {} {} {}", m, b, a), m + ".log") == 0);
  CHECK(lines_of(m) == expected);
  // refused: a shard missing, a shard twice, a shard of another sweep
  CHECK(run(fmt::format("merge --out {} {}", dir.file("x.jsonl"), a), m + ".log") == 1);
  CHECK_THAT(read_text(m + ".log"), Catch::Contains("10 of 20 points"));
  CHECK(run(fmt::format("merge --out {} {} {}", dir.file("x.jsonl"), a, a), m + ".log") == 1);
  CHECK_THAT(read_text(m + ".log"), Catch::Contains("given twice"));
  const std::string other = dir.write(
      "o.toml", sweep_text("[grid]\n\"network.latency_s\" = { from = 1e-6, to = 1e-3, points = "
                           "10, scale = \"log\" }\nmethod = [\"BS\", \"BSLBR\"]\n"));
  const std::string ob = dir.file("ob.jsonl");
  REQUIRE(run(fmt::format("sweep {} --out {} --shard 2/2 {}", other, ob, cache), ob + ".log") == 0);
  CHECK(run(fmt::format("merge --out {} {} {}", dir.file("x.jsonl"), a, ob), m + ".log") == 1);
  CHECK_THAT(read_text(m + ".log"), Catch::Contains("fingerprint"));
  CHECK_FALSE(std::filesystem::exists(dir.file("x.jsonl")));
  // resuming another sweep's file is refused too
  CHECK(run(fmt::format("sweep {} --out {} --resume {}", other, a, cache), m + ".log") == 1);
}

TEST_CASE("run: cases forked from one process equal cases run each in its own process", "[sweep]") {
  const TempDir dir("fork-vs-exec");
  const std::string cache = "--cache-dir " + dir.file("cache");
  const std::string forked = dir.file("forked.json"), exec = dir.file("exec.json");
  // the first run records the traces (live), the next two replay them
  REQUIRE(run(fmt::format("run {} --out {} {}", kBase, dir.file("live.json"), cache),
              forked + ".log") == 0);
  REQUIRE(run(fmt::format("run {} --out {} {}", kBase, forked, cache), forked + ".log") == 0);
  REQUIRE(run(fmt::format("run {} --out {} --per-process {}", kBase, exec, cache), exec + ".log") ==
          0);
  const auto a = doc_of(forked), b = doc_of(exec);
  REQUIRE(a["cases"].size() == 7);
  CHECK(a["cases"][0]["views_replayed"] == 4);
  CHECK(a == b);
  // and the live run gave the replayed numbers
  const auto live = doc_of(dir.file("live.json"));
  CHECK(live["cases"][0]["views_replayed"] == 0);
  CHECK(live["cases"][0]["breakdown_ms"] == a["cases"][0]["breakdown_ms"]);
}

TEST_CASE("a sweep on the dag rung computes every point in process, below SimGrid's CM02",
          "[sweep]") {
  const TempDir dir("sweep-dag");
  const std::string sweep = dir.write(
      "s.toml", sweep_text("[grid]\n\"network.latency_s\" = [1e-6, 1e-4]\n"
                           "method = [\"BS\", \"BSLMBRC\"]\nmodel = [\"CM02\", \"dag\"]\n"));
  const auto sw = load_sweep(sweep);
  REQUIRE(sw.points.size() == 8);
  CHECK_FALSE(sw.points[0].dag);
  CHECK(sw.points[1].dag);
  CHECK(sw.points[1].machine.model == "dag");
  CHECK(sw.points[1].scenario.run.model == "CM02"); // the traces are recorded in SimGrid
  const std::string out = dir.file("s.jsonl");
  REQUIRE(run(fmt::format("sweep {} --out {} --cache-dir {}", sweep, out, dir.file("cache")),
              out + ".log") == 0);
  const auto lines = lines_of(out);
  REQUIRE(lines.size() == 9);
  for (std::size_t i = 1; i < lines.size(); i += 2) {
    const auto& cm02 = lines[i].at("cases").at(0);
    const auto& dag = lines[i + 1].at("cases").at(0);
    REQUIRE(cm02["model"] == "CM02");
    REQUIRE(dag["model"] == "dag");
    CHECK(dag.at("stages") == cm02.at("stages")); // the same trace: the same bytes per round
    // the dag is the contention-free, ideal-protocol bound: below CM02 with the MPI protocol
    const double t_dag = dag.at("breakdown_ms").at("all"),
                 t_cm02 = cm02.at("breakdown_ms").at("all");
    CHECK(t_dag < t_cm02);
    CHECK(t_dag > 0.7 * t_cm02);
  }
  // the dag rung knows the star only
  const std::string ft = dir.write(
      "ft.toml", sweep_text("[grid]\nplatform = [\"fat-tree-64-4to1\"]\nmodel = [\"dag\"]\n"));
  CHECK_THAT(sweep_error(ft), Catch::Contains("star topology only"));
}

TEST_CASE("SIGINT and SIGTERM stop a sweep with exit status 130 and 143, its finished points kept",
          "[sweep]") {
  const TempDir dir("sweep-signal");
  const std::string sweep = dir.write(
      "s.toml", sweep_text("[grid]\n\"network.latency_s\" = { from = 1e-6, to = 1e-3, points = "
                           "10, scale = \"log\" }\nmethod = [\"BS\", \"BSLMBRC\"]\n"));
  // record the traces first, so that the signal lands among replays
  REQUIRE(run(fmt::format("sweep {} --out {} --cache-dir {}", sweep, dir.file("warm.jsonl"),
                          dir.file("cache")),
              dir.file("warm.log")) == 0);
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir.file(fmt::format("s{}.jsonl", sig));
    // the parent only: it must stop its children itself
    const int status = interrupt_sweep(sweep, out, dir.file("cache"), sig);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + sig);
    const std::size_t kept = line_count(out);
    CHECK(kept >= 3);
    CHECK(kept < 21);
    // every kept record is complete JSON
    CHECK(lines_of(out).size() == kept);
  }
}

TEST_CASE("run: --jobs 1 and --jobs 2, cold and warm cache, give the same results", "[sweep]") {
  const TempDir dir("determinism");
  auto run_with = [&](int jobs, const std::string& cache, const std::string& name) {
    const std::string out = dir.file(name + ".json");
    REQUIRE(run(fmt::format("run {} --out {} --jobs {} --cache-dir {}", kBase, out, jobs,
                            dir.file(cache)),
                out + ".log") == 0);
    return doc_of(out);
  };
  // two cold caches (each renders and records live), then both warm (replay)
  const auto cold1 = run_with(1, "cache-a", "cold-jobs1"),
             cold2 = run_with(2, "cache-b", "cold-jobs2");
  const auto warm1 = run_with(1, "cache-b", "warm-jobs1"),
             warm2 = run_with(2, "cache-a", "warm-jobs2");
  REQUIRE(cold1["cases"].size() == 7);
  CHECK(cold1["cases"][0]["views_replayed"] == 0);
  CHECK(warm1["cases"][0]["views_replayed"] == 4);
  CHECK(cold1 == cold2);
  CHECK(warm1 == warm2);
  // cold and warm differ only in saying where each view's work came from
  auto provenance_aside = [](nlohmann::json j) {
    for (auto& c : j["cases"])
      c.erase("views_replayed");
    return j;
  };
  CHECK(provenance_aside(cold1) == provenance_aside(warm1));
}
