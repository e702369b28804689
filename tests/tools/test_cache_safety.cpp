// Caches survive damage and company, runs survive interruption: a damaged or truncated cache
// entry (subimages, work trace) is found, said, and recomputed to the same result; two runs
// sharing one cache folder at once both succeed and leave it consistent; SIGINT and SIGTERM stop
// `run` and `accuracy` with 130 and 143, leave no result file, and the next run reuses what was
// finished.
#include "tests/support/json_fields.hpp"
#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using sortlast::testing::read_text;
using sortlast::testing::TempDir;
namespace fs = std::filesystem;

namespace {
const std::string kScene = std::string(SORTLAST_SOURCE_DIR) + "/tests/data/small_belly.toml";

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}
// The results without what legitimately changes between runs: wall times, the code version, and
// where each view's work came from (rendered and recorded, or read from the cache).
nlohmann::json comparable(nlohmann::json j) {
  return sortlast::testing::without_keys(std::move(j),
                                         {"wall_s", "code_version", "views_replayed"});
}
nlohmann::json doc_of(const std::string& path) {
  return nlohmann::json::parse(read_text(path));
}
int exit_code_of(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
int run(const std::string& args, const std::string& log) {
  return exit_code_of(
      std::system(fmt::format("{} {} > {} 2>&1", SORTLAST_PROGRAM, args, log).c_str()));
}
std::vector<std::string> entries(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}
std::size_t leftovers(const std::string& dir) { // temporaries of an interrupted write
  std::size_t k = 0;
  for (const auto& e : fs::directory_iterator(dir))
    k += e.path().filename().string().find(".tmp.") != std::string::npos;
  return k;
}
std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t k = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++k;
  return k;
}
int replayed(const nlohmann::json& doc) {
  int k = 0;
  for (const auto& c : doc["cases"])
    k += c["views_replayed"].get<int>();
  return k;
}
} // namespace

TEST_CASE("damaged and truncated cache entries are said and recomputed to the same result",
          "[cache]") {
  const TempDir dir("cache-damage");
  const std::string cache = dir.file("cache");
  // the reduced flagship scene with two methods
  const std::string scene =
      dir.write("two.toml", "[scene]\nvolume = \"belly\"\nsize = [64, 64, 91]\nscreen = [64, 64]\n"
                            "views = 4\nelevation_deg = 10.0\n[run]\nn = [8]\n"
                            "methods = [\"BS\", \"BSLMBRC\"]\n");
  auto run_to = [&](const std::string& name) {
    REQUIRE(
        run(fmt::format("run {} --out {} --cache-dir {}", scene, dir.file(name + ".json"), cache),
            dir.file(name + ".log")) == 0);
    return doc_of(dir.file(name + ".json"));
  };
  const nlohmann::json cold = run_to("cold");
  const auto subimages = entries(cache, ".subimages");
  const auto traces = entries(cache, ".trace");
  REQUIRE(subimages.size() == 4); // one per view: both methods share the binary tree
  REQUIRE(traces.size() == 8);    // one per method and view
  REQUIRE(replayed(cold) == 0);

  // one byte changed in the middle of each entry: in a pixel, a span or a counter
  for (const auto& f : entries(cache, "")) {
    std::string b = read_text(f);
    b[b.size() / 2] = char(b[b.size() / 2] ^ 0x10);
    spit(f, b);
  }
  const nlohmann::json flipped = run_to("flipped");
  const std::string flipped_log = read_text(dir.file("flipped.log"));
  INFO(flipped_log);
  CHECK(count_of(flipped_log, "damaged cache entry (checksum mismatch), rendering again") == 4);
  CHECK(count_of(flipped_log, "damaged work trace (checksum mismatch) (recording it again)") == 8);
  CHECK(replayed(flipped) == 0);
  CHECK(comparable(flipped) == comparable(cold));

  // every entry cut short, at a third of its length
  for (const auto& f : entries(cache, "")) {
    const std::string b = read_text(f);
    spit(f, b.substr(0, b.size() / 3));
  }
  const nlohmann::json cut = run_to("cut");
  const std::string cut_log = read_text(dir.file("cut.log"));
  INFO(cut_log);
  CHECK(count_of(cut_log, "damaged cache entry") == 4);
  CHECK(count_of(cut_log, "(recording it again)") == 8);
  CHECK(comparable(cut) == comparable(cold));

  // the recomputed entries are whole again: the next run reads every one, says nothing
  const nlohmann::json warm = run_to("warm");
  const std::string warm_log = read_text(dir.file("warm.log"));
  CHECK(warm_log.find("warning") == std::string::npos);
  CHECK(replayed(warm) == 8);
  CHECK(comparable(warm) == comparable(cold));
  CHECK(leftovers(cache) == 0);
}

TEST_CASE("two runs sharing one cache folder at once both succeed and leave it consistent",
          "[cache]") {
  const TempDir dir("cache-shared");
  const std::string cache = dir.file("cache");
  // the reference, on a cache of its own
  REQUIRE(run(fmt::format("run {} --out {} --cache-dir {}", kScene, dir.file("alone.json"),
                          dir.file("alone-cache")),
              dir.file("alone.log")) == 0);
  const nlohmann::json alone = doc_of(dir.file("alone.json"));
  // two at once on one empty cache: both render and record the same entries, racing
  const std::string cmd =
      fmt::format("{0} run {1} --out {2}/a.json --jobs 1 --cache-dir {3} > {2}/a.log 2>&1 & pa=$!; "
                  "{0} run {1} --out {2}/b.json --jobs 1 --cache-dir {3} > {2}/b.log 2>&1 & pb=$!; "
                  "wait $pa; ra=$?; wait $pb; rb=$?; test $ra -eq 0 && test $rb -eq 0",
                  SORTLAST_PROGRAM, kScene, dir.file(""), cache);
  REQUIRE(std::system(cmd.c_str()) == 0);
  INFO(read_text(dir.file("a.log")) << read_text(dir.file("b.log")));
  CHECK(comparable(doc_of(dir.file("a.json"))) == comparable(alone));
  CHECK(comparable(doc_of(dir.file("b.json"))) == comparable(alone));
  CHECK(read_text(dir.file("a.log")).find("warning") == std::string::npos);
  CHECK(read_text(dir.file("b.log")).find("warning") == std::string::npos);
  CHECK(leftovers(cache) == 0);
  CHECK(entries(cache, ".subimages").size() == 4);
  CHECK(entries(cache, ".trace").size() == 28);
  // and what they left is whole: a third run replays every case, warning-free
  REQUIRE(run(fmt::format("run {} --out {} --cache-dir {}", kScene, dir.file("c.json"), cache),
              dir.file("c.log")) == 0);
  CHECK(read_text(dir.file("c.log")).find("warning") == std::string::npos);
  CHECK(replayed(doc_of(dir.file("c.json"))) == 28);
}

namespace {
// Starts `sortlast ARGS...` and sends it `sig` once `ready()` holds; returns the wait status.
int interrupt_when(const std::vector<std::string>& args, const std::function<bool()>& ready,
                   int sig) {
  std::vector<char*> argv{const_cast<char*>(SORTLAST_PROGRAM)};
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execv(SORTLAST_PROGRAM, argv.data());
    ::_exit(127);
  }
  const auto t0 = std::chrono::steady_clock::now();
  while (!ready() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, sig);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}
} // namespace

TEST_CASE("SIGINT and SIGTERM stop run and accuracy with 130 and 143 leaving no result and the "
          "cache usable",
          "[cache][signal]") {
  for (const int sig : {SIGINT, SIGTERM}) {
    const TempDir dir(fmt::format("signal-{}", sig));
    const std::string cache = dir.file("cache");
    const std::string out = dir.file("run.json");
    // stopped among the simulations: after the first work trace is recorded
    const int status = interrupt_when(
        {"run", kScene, "--out", out, "--jobs", "1", "--cache-dir", cache},
        [&] { return fs::exists(cache) && !entries(cache, ".trace").empty(); }, sig);
    INFO("signal " << sig);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 128 + sig);
    CHECK_FALSE(fs::exists(out));
    CHECK(leftovers(dir.file("")) == 0);
    CHECK(leftovers(cache) == 0);
    const std::size_t finished = entries(cache, ".trace").size();
    CHECK(finished >= 1);
    CHECK(finished < 28);
    // the next run renders nothing again and replays every case that had finished
    REQUIRE(run(fmt::format("run {} --out {} --cache-dir {}", kScene, out, cache),
                dir.file("again.log")) == 0);
    CHECK(read_text(dir.file("again.log")).find("rendered view") == std::string::npos);
    CHECK(replayed(doc_of(out)) == int(finished));

    // accuracy: stopped while its warm-up is recording the traces on a cache of its own
    const std::string acache = dir.file("acache");
    const std::string aout = dir.file("accuracy.json");
    const int astatus = interrupt_when(
        {"accuracy", kScene, "--out", aout, "--cache-dir", acache},
        [&] { return fs::exists(acache) && !entries(acache, ".trace").empty(); }, sig);
    REQUIRE(WIFEXITED(astatus));
    CHECK(WEXITSTATUS(astatus) == 128 + sig);
    CHECK_FALSE(fs::exists(aout));
    CHECK(leftovers(acache) == 0);
  }
}
