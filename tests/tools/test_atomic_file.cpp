// Results written under a temporary name and renamed; a device is written in place, never
// replaced (a sweep's --out /dev/null once turned /dev/null into a file).
#include "tools/store/atomic_file.hpp"

#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/stat.h>
#include <thread>

namespace atomic_file_tests {

TEST_CASE("write_atomically writes a device in place and refuses it where a path is needed",
          "[store]") {
  const sortlast::testing::TempDir dir("atomic");
  const std::string fifo = dir.file("fifo");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  // a FIFO stands for /dev/null and /dev/stdout: writing must not put a file in its place
  // (the open returns once a reader has it open: a thread drains it)
  std::string drained;
  {
    std::thread drain([&] {
      std::ifstream in(fifo, std::ios::binary);
      drained.assign(std::istreambuf_iterator<char>(in), {});
    });
    sortlast::app::write_atomically(fifo, [](std::ostream& os) { os << "results\n"; });
    drain.join();
  }
  REQUIRE(drained == "results\n");
  REQUIRE(std::filesystem::is_fifo(fifo));
  REQUIRE_THROWS_WITH(sortlast::app::write_atomically_via_path(fifo, [](const std::string&) {}),
                      Catch::Contains("fifo: not a regular file (a device or pipe)"));
  REQUIRE(std::filesystem::is_fifo(fifo));
  // a regular file is still replaced whole
  const std::string file = dir.file("r.json");
  sortlast::app::write_atomically(file, [](std::ostream& os) { os << "one\n"; });
  sortlast::app::write_atomically(file, [](std::ostream& os) { os << "two\n"; });
  std::ifstream in(file);
  REQUIRE(std::string(std::istreambuf_iterator<char>(in), {}) == "two\n");
}

} // namespace atomic_file_tests
