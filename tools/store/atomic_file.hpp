#pragma once
// Result files are never half-written: write to a temporary name beside the target, then
// rename (atomic on POSIX file systems).
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>

namespace sortlast::app {

// Calls write(stream) on a temporary file, then renames it to `path`. On any exception the
// temporary is removed and the exception propagates.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);
// For writers that need a path of their own (libpng): write_to(temporary_path), then rename.
void write_atomically_via_path(const std::string& path,
                               const std::function<void(const std::string&)>& write_to);

// A temporary file that goes when the scope ends, also on an exception ("" : none): the input
// a command writes only for a child to read (a results file for tools/plot.py).
class RemovedAtExit {
public:
  explicit RemovedAtExit(std::string file) : file_(std::move(file)) {}
  ~RemovedAtExit();
  RemovedAtExit(const RemovedAtExit&) = delete;
  RemovedAtExit& operator=(const RemovedAtExit&) = delete;

private:
  std::string file_;
};

} // namespace sortlast::app
