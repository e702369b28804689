#include "tools/study/progress_line.hpp"

#include "scene/parallel.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace sortlast::app {

ProgressLine::ProgressLine(std::string phase)
    : phase_(std::move(phase)), t0_(std::chrono::steady_clock::now()), last_(t0_) {
  // only on a terminal, and only the outermost phase (a nested one would fight for the line)
  active_ = ::isatty(STDERR_FILENO) != 0 && !loop_progress();
  if (active_) loop_progress() = [this](int done, int count) { report(done, count); };
}

ProgressLine::~ProgressLine() {
  if (!active_) return;
  loop_progress() = nullptr;
  fmt::print(stderr, "\r\033[K"); // the line goes: what follows prints in its place
}

void ProgressLine::report(int done, int count) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (done < count && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - t0_).count();
  const double eta = done > 0 ? wall * (count - done) / done : 0;
  // the first percent or two say little about the rest: no ETA before them
  const std::string left = 50 * done >= count ? fmt::format(", ETA {:.0f} s", eta) : "";
  fmt::print(stderr, "\r\033[K{}: {:.0f} %{}", phase_, 100.0 * done / count, left);
}

} // namespace sortlast::app
