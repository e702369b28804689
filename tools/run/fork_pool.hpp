#pragma once
// Runs many jobs in forked children of this process, at most `parallel` at a time, each child
// handing its result back as a string through a pipe. There is no exec: a child starts with
// everything the parent prepared (scenario, machine, schedules, work traces) and builds a SimGrid
// engine of its own, so a case forked here simulates exactly as one run in a process of its own
// (SimGrid cannot reset an engine), without the program's start, parsing and trace reading.
//
// SIGINT and SIGTERM during a run stop it: no new child starts, the running ones are told to
// stop (SIGTERM), and Interrupted is thrown once they have ended. Results already handed to
// on_done stay valid.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace sortlast::app {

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

} // namespace sortlast::app
