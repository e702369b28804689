#pragma once
// Runs this program again in child processes, at most `jobs` at a time: one simulated case per
// process, because SimGrid cannot reset its engine, and both cores busy on independent cases.
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace sortlast::app {

struct ChildJob {
  std::vector<std::string> args; // after the program name
  std::string label;             // for messages
};

// Calls on_done(index) as each job finishes successfully. Throws std::runtime_error naming the
// first job that failed (after the running ones have finished; no new ones are started). A child
// running longer than timeout_s wall seconds (0: no limit) is killed and counts as failed.
void run_children(const std::vector<ChildJob>& jobs, int parallel,
                  const std::function<void(std::size_t)>& on_done, double timeout_s = 0);

// The per-child wall-time limit (--case-timeout) both pools apply (run_children here, run_forked
// in fork_pool.hpp): whether a child started at `started` is past timeout_s (0: no limit), and
// the failure message for one that was killed for it.
bool past_wall_limit(std::chrono::steady_clock::time_point started, double timeout_s);
std::string timed_out_message(const std::string& label, double timeout_s);

} // namespace sortlast::app
