// The memory estimates that refuse requests before anything is allocated (memory_estimate.hpp).
#include "compositing/memory_estimate.hpp"
#include "tests/support/memory_limit.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <limits>

using namespace sortlast;
using Catch::Matchers::Contains;

using sortlast::testing::MemoryLimit;

TEST_CASE("checked products never wrap", "[memory]") {
  REQUIRE(checked_product({16384, 16384, 16384}) == std::uint64_t(1) << 42);
  REQUIRE(checked_product({}) == 1u);
  REQUIRE(checked_product({0, std::numeric_limits<std::uint64_t>::max(), 7}) == 0u);
  // 2^31 x 2^31 x 2^31 = 2^93: overflows, where a wrapped product would be 0
  REQUIRE_FALSE(checked_product({1u << 31, 1u << 31, 1u << 31}).has_value());
  REQUIRE_FALSE(checked_product({std::uint64_t(1) << 32, std::uint64_t(1) << 32}).has_value());
  REQUIRE(checked_product({std::uint64_t(1) << 32, (std::uint64_t(1) << 32) - 1}).has_value());
}

TEST_CASE("byte counts print in binary units", "[memory]") {
  REQUIRE(format_bytes(512) == "512 B");
  REQUIRE(format_bytes(3 * 1024) == "3.0 KiB");
  REQUIRE(format_bytes(std::uint64_t(23.4 * (1 << 30))) == "23.4 GiB");
  REQUIRE(format_bytes(std::uint64_t(1) << 42) == "4.0 TiB");
}

TEST_CASE("the issue's two requests are estimated and refused", "[memory]") {
  const MemoryLimit limit("24G");
  // a 16384^3 volume of uint8 from a file: 2 bytes stored + 1 read per voxel
  REQUIRE(volume_bytes(16384, 16384, 16384, 1) == (std::uint64_t(3) << 42));
  REQUIRE_THAT(memory_refusal(volume_bytes(16384, 16384, 16384, 1)),
               Contains("needs about 12.0 TiB") && Contains("SORTLAST_MEMORY_LIMIT's 24.0 GiB"));
  // a 16384^2 screen at n = 1024: 4 GiB a screen, 2 x ceil-ish(1024^1/3) + 2 = 23 screens
  REQUIRE(frame_bytes(16384, 16384, 1024) == (std::uint64_t(23) << 32));
  REQUIRE_THAT(memory_refusal(frame_bytes(16384, 16384, 1024), " of subimages"),
               Contains("needs about 92.0 GiB of subimages, more than"));
  // what the project runs fits: 2048^2 at n = 1024 (whatif-scale), 4096^2 at n = 64 (heavy)
  REQUIRE(memory_refusal(frame_bytes(2048, 2048, 1024)).empty());
  REQUIRE(memory_refusal(frame_bytes(4096, 4096, 64)).empty());
  REQUIRE(memory_refusal(volume_bytes(512, 512, 730, 0)).empty());
  // counts beyond 64 bits are refused, not wrapped
  REQUIRE_FALSE(volume_bytes(1u << 31, 1u << 31, 1u << 31, 1).has_value());
  REQUIRE_THAT(memory_refusal(std::nullopt), Contains("more than 2^64 bytes"));
}

TEST_CASE("SORTLAST_MEMORY_LIMIT is read strictly", "[memory]") {
  {
    const MemoryLimit limit("1048576");
    REQUIRE(memory_limit_bytes() == 1048576u);
  }
  {
    const MemoryLimit limit("2T");
    REQUIRE(memory_limit_bytes() == std::uint64_t(2) << 40);
  }
  for (const char* bad : {"", "-1", "0", "lots", "8X", "99999999999999999999T"}) {
    const MemoryLimit limit(bad);
    REQUIRE_THROWS_WITH(memory_limit_bytes(), Contains("SORTLAST_MEMORY_LIMIT"));
  }
  REQUIRE(memory_limit_bytes() > 0); // unset: the machine's physical memory
}
