#include "tools/run/process_pool.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <fmt/format.h>
#include <map>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace sortlast::app {

namespace {
pid_t spawn(const ChildJob& job) {
  std::vector<std::string> args{"sortlast"};
  args.insert(args.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot fork a child process");
  if (pid == 0) {
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  return pid;
}
} // namespace

bool past_wall_limit(std::chrono::steady_clock::time_point started, double timeout_s) {
  return timeout_s > 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >
             timeout_s;
}

std::string timed_out_message(const std::string& label, double timeout_s) {
  return fmt::format("case {} timed out: still running after {} s of wall time "
                     "(killed; the limit is --case-timeout)",
                     label, timeout_s);
}

void run_children(const std::vector<ChildJob>& jobs, int parallel,
                  const std::function<void(std::size_t)>& on_done, double timeout_s) {
  parallel = std::max(1, parallel);
  using clock = std::chrono::steady_clock;
  struct Child {
    std::size_t index; // into jobs
    clock::time_point started;
    bool killed = false; // past its time limit, SIGKILL sent
  };
  std::map<pid_t, Child> running;
  std::size_t next = 0;
  std::string failure;
  while (next < jobs.size() || !running.empty()) {
    while (failure.empty() && next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      const pid_t child = spawn(jobs[next]);
      running[child] = Child{next, clock::now()};
      ++next;
    }
    if (running.empty()) break;
    int status = 0;
    // with a limit, poll (every 50 ms) so that a child past its time can be killed
    pid_t pid = 0;
    while (StopOnSignal::received() == 0 &&
           (pid = ::waitpid(-1, &status, timeout_s > 0 ? WNOHANG : 0)) == 0) {
      for (auto& [child, c] : running)
        if (!c.killed && past_wall_limit(c.started, timeout_s)) {
          ::kill(child, SIGKILL);
          c.killed = true;
        }
      ::usleep(50000);
    }
    if (StopOnSignal::received() != 0) {
      // a stop signal (StopOnSignal records it; waitpid returns EINTR): the running children are
      // told to stop and reaped, then Interrupted
      for (const auto& [child, c] : running)
        ::kill(child, SIGTERM);
      for (const auto& [child, c] : running) {
        int ignored = 0;
        while (::waitpid(child, &ignored, 0) < 0 && errno == EINTR) {
        }
      }
      StopOnSignal::throw_if_received();
    }
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) throw std::runtime_error("waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t index = it->second.index;
    const bool killed = it->second.killed;
    running.erase(it);
    if (killed) {
      if (failure.empty()) failure = timed_out_message(jobs[index].label, timeout_s);
    } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      if (failure.empty()) on_done(index);
    } else if (failure.empty()) {
      failure = fmt::format("case {} failed ({})", jobs[index].label,
                            WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status))
                                              : fmt::format("signal {}", WTERMSIG(status)));
    }
  }
  if (!failure.empty()) throw std::runtime_error(failure);
}

} // namespace sortlast::app
