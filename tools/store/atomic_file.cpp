#include "tools/store/atomic_file.hpp"

#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <pthread.h>
#include <stdexcept>
#include <unistd.h>

namespace sortlast::app {

namespace {
// Unique among processes and hosts: shards of one sweep on several nodes may share a cache on
// a network file system, where process ids repeat.
std::string temporary_for(const std::string& path) {
  char host[256] = "host";
  ::gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  return fmt::format("{}.tmp.{}.{}", path, host, static_cast<long>(::getpid()));
}
// Holds SIGINT, SIGTERM and SIGHUP back while a file is written and renamed: a process that dies
// of one (a forked case's child keeps their default action) then dies before or after the whole
// write, never between, so no temporary is left behind. A held signal is delivered at the end.
class SignalsHeld {
public:
  SignalsHeld() {
    sigset_t stop;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigaddset(&stop, SIGHUP);
    ::pthread_sigmask(SIG_BLOCK, &stop, &saved_);
  }
  ~SignalsHeld() { ::pthread_sigmask(SIG_SETMASK, &saved_, nullptr); }
  SignalsHeld(const SignalsHeld&) = delete;
  SignalsHeld& operator=(const SignalsHeld&) = delete;

private:
  sigset_t saved_{};
};
} // namespace

namespace {
// A device, pipe or socket there (/dev/null, /dev/stdout, a FIFO): renaming over it would put a
// file in its place, so it is written in place instead (or refused, where only a path will do).
bool special_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  return !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
         !std::filesystem::is_directory(st);
}
} // namespace

void write_atomically_via_path(const std::string& path,
                               const std::function<void(const std::string&)>& write_to) {
  if (special_file(path))
    throw std::runtime_error(
        fmt::format("{}: not a regular file (a device or pipe): expected a file to write", path));
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  const std::string tmp = temporary_for(path);
  const SignalsHeld held;
  try {
    write_to(tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (special_file(path)) { // nothing to replace atomically: the bytes go to the device
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", path));
    return;
  }
  write_atomically_via_path(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", path));
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", path));
  });
}

RemovedAtExit::~RemovedAtExit() {
  std::error_code ignored; // a destructor must not throw
  if (!file_.empty()) std::filesystem::remove(file_, ignored);
}

} // namespace sortlast::app
