#pragma once
// Runs this program again in child processes, at most `jobs` at a time: one simulated case per
// process, because SimGrid cannot reset its engine, and both cores busy on independent cases.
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

} // namespace sortlast::app
