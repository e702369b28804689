// The process pools' per-child time limit: a hung child is killed and named, the others' results
// stay valid, and the parent does not wait for the hung one (issue 24: accuracy waited forever).
#include "tools/run/process_pool.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

using namespace sortlast::app;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

TEST_CASE("a forked child past its time limit is killed and the failure names it", "[pool]") {
  std::vector<std::string> results(3);
  ForkJobs jobs;
  jobs.count = 3;
  jobs.work = [](std::size_t i) {
    if (i == 1) std::this_thread::sleep_for(std::chrono::seconds(60)); // hangs
    return "done " + std::to_string(i);
  };
  jobs.label = [](std::size_t i) { return "job-" + std::to_string(i); };
  jobs.on_done = [&](std::size_t i, std::string&& text) { results[i] = std::move(text); };
  jobs.timeout_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  std::string message;
  try {
    run_forked(jobs, 2);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  const double wall = seconds_since(t0);
  INFO(message);
  CHECK(message.find("job-1 timed out") != std::string::npos);
  CHECK(message.find("--case-timeout") != std::string::npos);
  CHECK(results[0] == "done 0"); // started beside the hung one, finished first
  CHECK(wall < 20);              // not the hung child's 60 s
}

TEST_CASE("without a limit, or within it, forked jobs all finish", "[pool]") {
  for (double limit : {0.0, 30.0}) {
    std::vector<std::string> results(4);
    ForkJobs jobs;
    jobs.count = 4;
    jobs.work = [](std::size_t i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      return std::to_string(i * i);
    };
    jobs.label = [](std::size_t i) { return std::to_string(i); };
    jobs.on_done = [&](std::size_t i, std::string&& text) { results[i] = std::move(text); };
    jobs.timeout_s = limit;
    run_forked(jobs, 2);
    CHECK(results == std::vector<std::string>{"0", "1", "4", "9"});
  }
}

TEST_CASE("an exec'd child past its time limit is killed and the failure names it", "[pool]") {
  // run_children re-executes /proc/self/exe, here this test program: its argument names the
  // hidden case below, which sleeps
  const std::vector<ChildJob> jobs = {{{"pool helper: sleeps for a minute"}, "sleeper"}};
  const auto t0 = std::chrono::steady_clock::now();
  std::string message;
  try {
    run_children(
        jobs, 1, [](std::size_t) {}, 0.5);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  INFO(message);
  CHECK(message.find("sleeper timed out") != std::string::npos);
  CHECK(seconds_since(t0) < 20);
}

// Not a test: the child that the case above runs (tests/CMakeLists.txt leaves it out of CTest).
TEST_CASE("pool helper: sleeps for a minute", "[.pool-helper]") {
  std::this_thread::sleep_for(std::chrono::seconds(60));
}
