#pragma once
// SimGrid allows one simulation per process, so whatever simulates more than once (the tests,
// the calibration's engine evaluations) runs each in a forked child and gets its results back
// as JSON through a pipe (as WRENCH's tests fork).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace sortlast::app {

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
