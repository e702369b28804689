#pragma once
// The process pools: SimGrid cannot reset its engine, so every simulation runs in a child
// process of its own. Three ways, one module (implemented in process_pool_fork.cpp and
// process_pool_exec.cpp):
//   - run_forked: many jobs in forked children, at most `parallel` at a time (the commands);
//   - run_children: this program run again, exec'd, at most `jobs` at a time (--per-process);
//   - in_child: one function in one forked child, its result back as JSON (the tests, the
//     calibration's engine evaluations).
// Both pools apply the same wall-time limit per child (--case-timeout) and stop on SIGINT or
// SIGTERM.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace sortlast::app {

// --- forked children (process_pool_fork.cpp) ---
// Runs many jobs in forked children of this process, at most `parallel` at a time, each child
// handing its result back as a string through a pipe. There is no exec: a child starts with
// everything the parent prepared (scenario, machine, schedules, work traces) and builds a SimGrid
// engine of its own, so a case forked here simulates exactly as one run in a process of its own
// (SimGrid cannot reset an engine), without the program's start, parsing and trace reading.
//
// SIGINT and SIGTERM during a run stop it: no new child starts, the running ones are told to
// stop (SIGTERM), and Interrupted is thrown once they have ended. Results already handed to
// on_done stay valid.

struct Interrupted : std::runtime_error {
  explicit Interrupted(int signal);
  int signal;
  int exit_code() const { return 128 + signal; } // the shell's convention: 130, 143
};

struct ForkJobs {
  std::size_t count = 0;
  std::function<std::string(std::size_t)> work;  // runs in the child
  std::function<std::string(std::size_t)> label; // names a job in messages
  // in the parent, as each job's result arrives (in completion order)
  std::function<void(std::size_t, std::string&&)> on_done;
  // A child running longer than this (seconds of wall time; 0: no limit) is killed and the run
  // fails naming its job, so a hung child cannot make the parent wait forever.
  double timeout_s = 0;
};

// Throws std::runtime_error naming the first job that failed (its child printed why), after the
// running ones have finished; Interrupted if a signal stopped the run.
void run_forked(const ForkJobs& jobs, int parallel);

// Installs (for the lifetime of the object) SIGINT/SIGTERM handlers that record the signal, so
// that long loops in the parent can stop cleanly; run_forked installs one itself.
class StopOnSignal {
public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  static int received(); // 0, or the signal that arrived
  static void throw_if_received();

private:
  struct Saved;
  Saved* saved_;
};

// --- exec'd children (process_pool_exec.cpp) ---
// Runs this program again in child processes, at most `jobs` at a time: one simulated case per
// process, because SimGrid cannot reset its engine, and both cores busy on independent cases.

struct ChildJob {
  std::vector<std::string> args; // after the program name
  std::string label;             // for messages
};

// Calls on_done(index) as each job finishes successfully. Throws std::runtime_error naming the
// first job that failed (after the running ones have finished; no new ones are started). A child
// running longer than timeout_s wall seconds (0: no limit) is killed and counts as failed.
void run_children(const std::vector<ChildJob>& jobs, int parallel,
                  const std::function<void(std::size_t)>& on_done, double timeout_s = 0);

// The per-child wall-time limit (--case-timeout) both pools apply (run_children and
// run_forked): whether a child started at `started` is past timeout_s (0: no limit), and the
// failure message for one that was killed for it.
bool past_wall_limit(std::chrono::steady_clock::time_point started, double timeout_s);
std::string timed_out_message(const std::string& label, double timeout_s);

// --- one forked child, its result as JSON ---
// SimGrid allows one simulation per process, so whatever simulates more than once (the tests,
// the calibration's engine evaluations) runs each in a forked child and gets its results back
// as JSON through a pipe (as WRENCH's tests fork).

template <class Fn> nlohmann::json in_child(Fn&& fn) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::cout.flush(); // or the child would print the parent's buffered output again
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    std::string out;
    int code = 0;
    try {
      out = nlohmann::json(fn()).dump();
    } catch (const std::exception& e) {
      out = nlohmann::json{{"error", e.what()}}.dump();
      code = 3;
    }
    std::size_t done = 0;
    while (done < out.size()) {
      const ssize_t w = ::write(fds[1], out.data() + done, out.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
    ::close(fds[1]);
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string text;
  char buf[65536];
  for (ssize_t r; (r = ::read(fds[0], buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(r));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status)) throw std::runtime_error("simulation child crashed");
  nlohmann::json j =
      text.empty() ? nlohmann::json{{"error", "child wrote nothing"}} : nlohmann::json::parse(text);
  if (WEXITSTATUS(status) != 0 && !j.contains("error")) j["error"] = "child failed";
  return j;
}

} // namespace sortlast::app
