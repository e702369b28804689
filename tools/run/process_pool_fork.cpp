#include "tools/run/process_pool.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <malloc.h>
#include <map>
#include <poll.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace sortlast::app {

Interrupted::Interrupted(int sig)
    : std::runtime_error(fmt::format("interrupted by signal {}", sig)), signal(sig) {}

namespace {
volatile std::sig_atomic_t g_signal = 0;
int g_depth = 0; // nested StopOnSignal objects: the outermost installs and restores
extern "C" void record_signal(int sig) {
  g_signal = sig;
}
} // namespace

struct StopOnSignal::Saved {
  struct sigaction interrupt {};
  struct sigaction terminate {};
};

StopOnSignal::StopOnSignal() : saved_(nullptr) {
  if (g_depth++ > 0) return;
  saved_ = new Saved; // (a signal recorded before stays recorded: the process is stopping)
  struct sigaction sa {};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0; // no SA_RESTART: a blocking poll or waitpid returns with EINTR
  ::sigaction(SIGINT, &sa, &saved_->interrupt);
  ::sigaction(SIGTERM, &sa, &saved_->terminate);
}

StopOnSignal::~StopOnSignal() {
  --g_depth;
  if (!saved_) return;
  ::sigaction(SIGINT, &saved_->interrupt, nullptr);
  ::sigaction(SIGTERM, &saved_->terminate, nullptr);
  delete saved_;
}

int StopOnSignal::received() {
  return static_cast<int>(g_signal);
}

void StopOnSignal::throw_if_received() {
  if (g_signal != 0) throw Interrupted(static_cast<int>(g_signal));
}

namespace {
struct Child {
  pid_t pid;
  std::size_t index;
  std::string output;
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  bool timed_out = false;
};

bool write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

Child start(const ForkJobs& jobs, std::size_t index, int& read_fd) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("cannot create a pipe for a child process");
  std::cout.flush(); // or a child would print the parent's buffered output again
  std::fflush(nullptr);
  // the stop signals wait until the child has its own handlers (default: die of them)
  sigset_t stop, before;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  ::sigprocmask(SIG_BLOCK, &stop, &before);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("cannot fork a child process");
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM); // a parent killed with -9 takes its children along
    ::sigprocmask(SIG_SETMASK, &before, nullptr);
    if (::getppid() != parent) ::_exit(1); // the parent died before the line above
    int code = 0;
    // the job runs on a thread of its own, so its allocations come from a fresh malloc arena:
    // in the inherited main arena every allocation searched the parent's free chunks, copying
    // each page it touched (measured: half of a replayed case's time, docs/performance.md)
    // the stop signals go to the job's thread only: atomic_file.hpp holds them back on the
    // writing thread while a file is written, which a main thread open to them would undo
    // (the process would die of one mid-write and leave a temporary behind)
    sigset_t stop_signals, open_mask;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    sigaddset(&stop_signals, SIGHUP);
    ::pthread_sigmask(SIG_BLOCK, &stop_signals, &open_mask);
    std::thread job([&] {
      ::pthread_sigmask(SIG_SETMASK, &open_mask, nullptr);
      try {
        if (!write_all(fds[1], jobs.work(index))) code = 1;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "sortlast: error: %s\n", e.what());
        code = 1;
      }
    });
    job.join();
    ::close(fds[1]);
    std::fflush(nullptr);
    ::_exit(code);
  }
  ::sigprocmask(SIG_SETMASK, &before, nullptr);
  ::close(fds[1]);
  read_fd = fds[0];
  return {pid, index, {}};
}
} // namespace

namespace {
// The running children; on the way out (an exception included) every one still running is
// told to stop and reaped, so none is left behind.
struct Running {
  std::map<int, Child> children; // by the read end of its pipe
  ~Running() {
    for (auto& [fd, c] : children) {
      ::kill(c.pid, SIGTERM);
      ::close(fd);
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }
};
} // namespace

void run_forked(const ForkJobs& jobs, int parallel) {
  const StopOnSignal stop;
  // the heap's free chunks merged and its free pages returned before the children inherit it:
  // a child's first allocations would otherwise merge them again, copying every page it
  // touches (measured: a third of a replayed case's time, docs/performance.md)
  ::malloc_trim(0);
  parallel = std::max(1, parallel);
  Running running;
  std::size_t next = 0;
  std::string failure;
  bool told_to_stop = false;
  while (next < jobs.count || !running.children.empty()) {
    const bool stopping = !failure.empty() || StopOnSignal::received() != 0;
    if (stopping && !told_to_stop) { // a failure or a signal: the others stop too
      for (const auto& [fd, c] : running.children)
        ::kill(c.pid, SIGTERM);
      told_to_stop = true;
    }
    while (!stopping && next < jobs.count && static_cast<int>(running.children.size()) < parallel) {
      int fd = -1;
      Child c = start(jobs, next, fd);
      running.children.emplace(fd, std::move(c));
      ++next;
    }
    if (running.children.empty()) break;
    std::vector<pollfd> fds;
    for (const auto& [fd, c] : running.children)
      fds.push_back({fd, POLLIN, 0});
    // a bounded wait: a signal that lands between the check above and the poll is seen soon
    if (::poll(fds.data(), fds.size(), 200) < 0) {
      if (errno == EINTR) continue; // a signal: handled at the top of the loop
      throw std::runtime_error("poll failed");
    }
    if (jobs.timeout_s > 0) // a child past its time is killed; its pipe then ends below
      for (auto& [fd, c] : running.children)
        if (!c.timed_out && past_wall_limit(c.started, jobs.timeout_s)) {
          ::kill(c.pid, SIGKILL);
          c.timed_out = true;
        }
    for (const pollfd& p : fds) {
      if (p.revents == 0) continue;
      Child& c = running.children.at(p.fd);
      char buf[65536];
      const ssize_t r = ::read(p.fd, buf, sizeof buf);
      if (r < 0 && errno == EINTR) continue;
      if (r > 0) {
        c.output.append(buf, static_cast<std::size_t>(r));
        continue;
      }
      // end of file: the child has finished (or died)
      ::close(p.fd);
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
      const std::size_t index = c.index;
      const bool timed_out = c.timed_out;
      std::string output = std::move(c.output);
      running.children.erase(p.fd);
      if (timed_out) {
        if (failure.empty()) failure = timed_out_message(jobs.label(index), jobs.timeout_s);
      } else if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        jobs.on_done(index, std::move(output)); // valid even when the run is stopping
      } else if (failure.empty() && StopOnSignal::received() == 0) {
        failure = fmt::format("case {} failed ({})", jobs.label(index),
                              WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status))
                                                : fmt::format("signal {}", WTERMSIG(status)));
      }
    }
  }
  StopOnSignal::throw_if_received();
  if (!failure.empty()) throw std::runtime_error(failure);
}

} // namespace sortlast::app
