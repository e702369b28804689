#include "tools/sortlast/python_plot.hpp"

#include "tools/sortlast/commands.hpp"
#include "tools/study/scenario.hpp"

#include <cstdlib>
#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace sortlast::cli {

namespace {
// The exit status of `program args...` (127 when it cannot be started); quiet: output to
// /dev/null.
int run(const std::vector<std::string>& argv, bool quiet) {
  std::fflush(stdout); // the child must not repeat what is buffered
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(fmt::format("cannot fork to run {}", argv[0]));
  if (pid == 0) {
    if (quiet) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
    }
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const std::string& a : argv)
      args.push_back(const_cast<char*>(a.c_str())); // execvp does not write them
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
} // namespace

std::string plotting_python() {
  std::vector<std::string> tried;
  if (const char* env = std::getenv("SORTLAST_PYTHON"); env && *env) tried.emplace_back(env);
  tried.emplace_back("/usr/bin/python3");
  tried.emplace_back("python3");
  for (const std::string& python : tried)
    if (run({python, "-c", "import matplotlib"}, true) == 0) return python;
  throw std::runtime_error(
      fmt::format("no Python with matplotlib (tried {}): apt-get install python3-matplotlib, or "
                  "set SORTLAST_PYTHON",
                  fmt::join(tried, ", ")));
}

void run_plot(const std::vector<std::string>& args) {
  std::vector<std::string> argv{plotting_python(), app::source_tree_path("tools/plot.py")};
  argv.insert(argv.end(), args.begin(), args.end());
  const int status = run(argv, false);
  if (status == 1) throw ChildReported{}; // plot.py's one line names the file and the problem
  if (status != 0)
    throw std::runtime_error(
        fmt::format("tools/plot.py {} failed (exit {})", fmt::join(args, " "), status));
}

} // namespace sortlast::cli
