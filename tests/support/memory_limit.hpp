#pragma once
// Sets SORTLAST_MEMORY_LIMIT for one scope (restoring what was there), so tests of the memory
// refusals do not depend on how much memory this machine has.
#include <cstdlib>
#include <optional>
#include <string>

namespace sortlast::testing {

class MemoryLimit {
public:
  explicit MemoryLimit(const char* value) {
    if (const char* before = std::getenv(kName)) saved_ = before;
    ::setenv(kName, value, 1);
  }
  ~MemoryLimit() {
    if (saved_)
      ::setenv(kName, saved_->c_str(), 1);
    else
      ::unsetenv(kName);
  }
  MemoryLimit(const MemoryLimit&) = delete;
  MemoryLimit& operator=(const MemoryLimit&) = delete;

private:
  static constexpr const char* kName = "SORTLAST_MEMORY_LIMIT";
  std::optional<std::string> saved_;
};

} // namespace sortlast::testing
