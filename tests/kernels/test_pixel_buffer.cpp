// PixelBuffer's memory: lazy until written, and resident after make_resident (compositor.hpp:
// what a timed run does before its clock starts), checked with mincore(2), not by timing.
#include "compositing/pixel_buffer.hpp"

#include <catch2/catch.hpp>
#include <sys/mman.h>
#include <unistd.h>
#include <vector>

using namespace sortlast;

namespace pixel_buffer_test {
// Pages of the buffer the kernel holds in memory (mincore's low bit per page).
std::size_t resident_pages(const PixelBuffer& b, std::size_t& pages) {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t bytes = b.size() * sizeof(Pixel);
  pages = (bytes + page - 1) / page;
  std::vector<unsigned char> v(pages);
  REQUIRE(::mincore(const_cast<Pixel*>(b.data()), bytes, v.data()) == 0);
  std::size_t n = 0;
  for (unsigned char c : v)
    n += c & 1u;
  return n;
}
} // namespace pixel_buffer_test

TEST_CASE("a mapped pixel buffer is lazy until make_resident writes every page", "[pixel_buffer]") {
  PixelBuffer b(1 << 20); // 16 MiB of pixels: a mapping of its own
  REQUIRE(b.page_pixels() > 0);
  std::size_t pages = 0;
  REQUIRE(pixel_buffer_test::resident_pages(b, pages) == 0);
  b[12345].a = 0.5f;
  // one page, or one transparent huge page (2 MiB) where the kernel backs mappings with them
  const std::size_t after_one = pixel_buffer_test::resident_pages(b, pages);
  REQUIRE(after_one >= 1);
  REQUIRE(after_one <= 512);
  REQUIRE(pages == 4096);
  b.make_resident();
  REQUIRE(pixel_buffer_test::resident_pages(b, pages) == pages);
  // and nothing changed: every pixel blank but the one written
  std::size_t nonblank = 0;
  for (const Pixel& p : b)
    nonblank += p.a != 0.0f || p.r != 0.0f || p.g != 0.0f || p.b != 0.0f;
  REQUIRE(nonblank == 1);
  REQUIRE(b[12345].a == 0.5f);
}
