// Message sizes against tests/support/naive_packer.hpp: every processor's header and payload bytes
// at every stage, recomputed from the subimages with per-pixel loops, for every binary-swap method
// with a raw or RLE payload. The kernels' own counters and records are not consulted.
#include "compositing/inprocess.hpp"
#include "compositing/synthetic.hpp"
#include "tests/support/naive_packer.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

using namespace sortlast;

namespace {
void require_sizes_match(const Method& m, const std::vector<Image>& scene, int stages) {
  const naive::PackerResult want = naive::pack_binary_swap(m, scene);
  const InProcessResult got = run_in_process(m, scene, VisibilityOrder::uniform(stages, true));
  REQUIRE(got.processors.size() == scene.size());
  std::uint64_t payload_total = 0;
  for (std::size_t r = 0; r < scene.size(); ++r) {
    REQUIRE(got.processors[r].stages.size() == static_cast<std::size_t>(stages));
    for (int k = 0; k < stages; ++k) {
      const StageRecord& s = got.processors[r].stages[static_cast<std::size_t>(k)];
      const naive::PackedSizes& n = want.sent[r][static_cast<std::size_t>(k)];
      INFO("processor " << r << " stage " << k + 1);
      REQUIRE(s.sends.size() == 1);
      REQUIRE(s.sends[0].pixels == n.footprint_pixels);
      REQUIRE(s.sends[0].header_bytes == n.header);
      REQUIRE(s.sends[0].payload_bytes == n.payload);
      payload_total += n.payload;
    }
  }
  std::vector<bool> nonblank(got.final_image.area());
  for (int y = 0; y < got.final_image.height(); ++y)
    for (int x = 0; x < got.final_image.width(); ++x)
      nonblank[static_cast<std::size_t>(y) * got.final_image.width() + x] =
          got.final_image.at(x, y).a != 0.0f;
  REQUIRE(nonblank == want.final_nonblank);
  REQUIRE(payload_total > 0); // the scenes are not blank: something was sized
}

const char* const kMethods[] = {"BS",
                                "BSBRC",
                                "BSLC",
                                "BSLBR",
                                "BSLBRC",
                                "BSLMBR",
                                "BSLMBRC",
                                "bswap-block-MBR-raw",
                                "bswap-block-MBR-RLE"};
} // namespace

TEST_CASE("message sizes equal the naive packer's on blob scenes", "[methods][bytes]") {
  for (int n : {2, 4, 8, 16}) {
    int stages = 0;
    while ((1 << stages) < n)
      ++stages;
    // odd sizes: the low half of a block split gets the extra column or row
    const auto scene = random_blob_scene(67, 45, n, 90 + static_cast<std::uint64_t>(n));
    for (const char* name : kMethods) {
      INFO(fmt::format("{} n {}", name, n));
      require_sizes_match(method_by_name(name), scene, stages);
    }
  }
}

TEST_CASE("message sizes equal the naive packer's on scattered pixels", "[methods][bytes]") {
  // isolated pixels make many short runs and ragged spans; some subimages are blank
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    std::vector<Image> scene;
    for (int r = 0; r < 8; ++r)
      scene.push_back(r == 5 ? Image(37, 29)
                             : random_sparse(37, 29, 0.02 + 0.05 * r, 40 * seed + r));
    for (const char* name : kMethods) {
      INFO(fmt::format("{} seed {}", name, seed));
      require_sizes_match(method_by_name(name), scene, 3);
    }
  }
}
