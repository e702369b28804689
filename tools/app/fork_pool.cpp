#include "fork_pool.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <map>
#include <poll.h>
#include <sys/wait.h>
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
  g_signal = 0;
  saved_ = new Saved;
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
};

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t w = ::write(fd, s.data() + done, s.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

Child start(const ForkJobs& jobs, std::size_t index, int& read_fd) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("cannot create a pipe for a child process");
  std::cout.flush(); // or a child would print the parent's buffered output again
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot fork a child process");
  if (pid == 0) {
    ::close(fds[0]);
    // the child dies of the signals the parent records (the parent tells it to stop)
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    int code = 0;
    try {
      write_all(fds[1], jobs.work(index));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "sortlast: error: %s\n", e.what());
      code = 1;
    }
    ::close(fds[1]);
    std::fflush(nullptr);
    ::_exit(code);
  }
  ::close(fds[1]);
  read_fd = fds[0];
  return {pid, index, {}};
}
} // namespace

void run_forked(const ForkJobs& jobs, int parallel) {
  const StopOnSignal stop;
  parallel = std::max(1, parallel);
  std::map<int, Child> running; // by the read end of its pipe
  std::size_t next = 0;
  std::string failure;
  bool told_to_stop = false;
  while (next < jobs.count || !running.empty()) {
    const bool stopping = !failure.empty() || StopOnSignal::received() != 0;
    if (stopping && !told_to_stop && StopOnSignal::received() != 0) {
      for (const auto& [fd, c] : running)
        ::kill(c.pid, SIGTERM);
      told_to_stop = true;
    }
    while (!stopping && next < jobs.count && static_cast<int>(running.size()) < parallel) {
      int fd = -1;
      Child c = start(jobs, next, fd);
      running.emplace(fd, std::move(c));
      ++next;
    }
    if (running.empty()) break;
    std::vector<pollfd> fds;
    for (const auto& [fd, c] : running)
      fds.push_back({fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue; // a signal: handled at the top of the loop
      throw std::runtime_error("poll failed");
    }
    for (const pollfd& p : fds) {
      if (p.revents == 0) continue;
      Child& c = running.at(p.fd);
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
      std::string output = std::move(c.output);
      running.erase(p.fd);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        if (failure.empty() && StopOnSignal::received() == 0)
          jobs.on_done(index, std::move(output));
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
