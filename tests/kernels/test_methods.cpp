// The seven methods, and the byte-codec aliases (BSLBR-zlib, ..., BSLMBR-LZ4), end to end
// through the in-process driver.
#include "compositing/inprocess.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

using namespace sortlast;

namespace {
std::uint64_t total_sent(const InProcessResult& r) {
  std::uint64_t b = 0;
  for (const auto& p : r.processors)
    for (const auto& s : p.stages)
      b += s.bytes_sent();
  return b;
}
std::uint64_t total_received(const InProcessResult& r) {
  std::uint64_t b = 0;
  for (const auto& p : r.processors)
    for (const auto& s : p.stages)
      b += s.bytes_received();
  return b;
}
VisibilityOrder mixed_order(int stages) {
  std::vector<bool> f(static_cast<std::size_t>(stages));
  for (std::size_t b = 0; b < f.size(); ++b)
    f[b] = (b % 3) != 1;
  return VisibilityOrder(f);
}
} // namespace

TEST_CASE("every alias equals the serial reference for n = 1, 2, 4, 8, 64", "[methods]") {
  for (int n : {1, 2, 4, 8, 64}) {
    const auto scene = random_blob_scene(96, 80, n, 1000 + static_cast<std::uint64_t>(n));
    const VisibilityOrder order = mixed_order(binary_swap_stages(n));
    const auto ftb = order.front_to_back(n);
    const Image ref_float = composite_reference(scene, ftb);
    const ImageLD exact = composite_reference_long_double(scene, ftb);
    REQUIRE(error_to_bound_ratio(ref_float, exact, linear_composite_bound(n)) <= 1.0);
    for (const Method& m : method_aliases()) {
      INFO(fmt::format("method {} n {}", m.name, n));
      const InProcessResult r = run_in_process(m, scene, order);
      REQUIRE(error_to_bound_ratio(r.final_image, exact, tree_composite_bound(n)) <= 1.0);
      REQUIRE(max_abs_difference(r.final_image, ref_float) <=
              tree_composite_bound(n).max_abs() + linear_composite_bound(n).max_abs());
      REQUIRE(total_sent(r) == total_received(r));
      for (const auto& p : r.processors) {
        REQUIRE(p.stages.size() == static_cast<std::size_t>(binary_swap_stages(n)));
        for (const auto& s : p.stages) {
          REQUIRE(s.pack.bytes_produced == s.bytes_sent());
          if (m.codec == Codec::None) REQUIRE(s.payload_bytes_sent() == 16 * s.pixels_sent());
          if (m.codec == Codec::Rle)
            REQUIRE(s.payload_bytes_sent() <= rle_worst_case_bytes(s.pixels_sent()));
          if (m.codec == Codec::Zlib || m.codec == Codec::Lz4) {
            // what went into the compressor is the raw footprint; out came at most its bound
            const std::uint64_t in = 16 * s.pixels_sent();
            REQUIRE(s.pack.zlib_compressed + s.pack.lz4_compressed == in);
            REQUIRE(s.payload_bytes_sent() <= in + in / 100 + 64 * s.sends.size());
            REQUIRE(s.absorb.zlib_decompressed + s.absorb.lz4_decompressed ==
                    16 * s.absorb.composited);
          }
        }
      }
    }
  }
}

TEST_CASE("the final image does depend on the visibility order", "[methods]") {
  // Guards the test above: with the reverse order the result must differ beyond the bound.
  const int n = 8;
  const auto scene = random_blob_scene(64, 64, n, 7);
  const ImageD ref = composite_reference_double(scene, mixed_order(3).front_to_back(n));
  std::vector<bool> flipped(3);
  for (int b = 0; b < 3; ++b)
    flipped[static_cast<std::size_t>(b)] = !mixed_order(3).low_in_front(b);
  const InProcessResult r =
      run_in_process(method_by_name("BSLMBRC"), scene, VisibilityOrder(flipped));
  REQUIRE(max_abs_difference(r.final_image, ref) > 100 * tree_composite_bound(n).max_abs());
}

TEST_CASE("dense images: every method sends half its current region per stage", "[methods]") {
  const int w = 64, h = 64, n = 64;
  std::vector<Image> scene;
  scene.reserve(n);
  for (int i = 0; i < n; ++i)
    scene.push_back(random_sparse(w, h, 1.0, 2000 + static_cast<std::uint64_t>(i)));
  const std::uint64_t A = static_cast<std::uint64_t>(w) * h;
  for (const Method& m : method_aliases()) {
    INFO(m.name);
    const InProcessResult r = run_in_process(m, scene, VisibilityOrder::uniform(6, true));
    for (const auto& p : r.processors) {
      std::uint64_t pixels = 0;
      for (std::size_t k = 0; k < p.stages.size(); ++k) {
        const auto& s = p.stages[k];
        REQUIRE(s.pixels_sent() == A >> (k + 1)); // A/2, A/4, ...
        if (m.codec == Codec::Rle) REQUIRE(s.payload_bytes_sent() == 16 * s.pixels_sent() + 8);
        // every received pixel goes through over once
        REQUIRE(s.absorb.composited == A >> (k + 1));
        pixels += s.pixels_sent();
      }
      REQUIRE(pixels == A - A / n); // A (1 - 1/n)
    }
  }
}

TEST_CASE("blank subimages send only headers", "[methods]") {
  const int n = 8;
  const std::vector<Image> scene(n, Image(40, 24));
  for (const Method& m : method_aliases()) {
    INFO(m.name);
    const InProcessResult r = run_in_process(m, scene, VisibilityOrder::uniform(3, true));
    REQUIRE(r.final_image.count_nonblank() == 0);
    for (const auto& p : r.processors)
      for (const auto& s : p.stages) {
        REQUIRE(s.absorb.composited == 0);
        if (m.rect != RectMode::None) REQUIRE(s.payload_bytes_sent() == 0);
        // without a rectangle, RLE still says "all blank" in one run header
        else if (m.codec == Codec::Rle)
          REQUIRE(s.payload_bytes_sent() == kRunHeaderBytes);
        REQUIRE(s.header_bytes_sent() <= 32);
      }
  }
}

TEST_CASE("disjoint bands: the result equals each band's owner pixel for pixel", "[methods]") {
  for (int n : {2, 8, 64}) {
    for (bool rows : {true, false}) {
      const int w = 128, h = 128;
      const Image full = random_sparse(w, h, 0.7, 3000 + static_cast<std::uint64_t>(n));
      std::vector<Image> scene(static_cast<std::size_t>(n), Image(w, h));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const int band = (rows ? y : x) * n / (rows ? h : w);
          scene[static_cast<std::size_t>(band)].at(x, y) = full.at(x, y);
        }
      for (const Method& m : method_aliases()) {
        INFO(fmt::format("{} n {} rows {}", m.name, n, rows));
        const InProcessResult r = run_in_process(m, scene, mixed_order(binary_swap_stages(n)));
        REQUIRE(r.final_image.pixels() == full.pixels());
      }
    }
  }
}

TEST_CASE("bounding rectangles cut traffic on a sparse scene, MBR most", "[methods]") {
  // A ring defeats a single BR: its hole is inside the rectangle but outside the spans.
  const int w = 128, h = 128, n = 4;
  std::vector<Image> scene(static_cast<std::size_t>(n), Image(w, h));
  SplitMix64 rng(5);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - 63.5, dy = y - 63.5, d2 = dx * dx + dy * dy;
      if (d2 < 50.0 * 50.0 && d2 > 40.0 * 40.0)
        scene[static_cast<std::size_t>((x + y) % n)].at(x, y) = random_pixel(rng, 0.5f);
    }
  auto sent = [&](const char* name) {
    return total_sent(
        run_in_process(method_by_name(name), scene, VisibilityOrder::uniform(2, true)));
  };
  REQUIRE(sent("BSLMBR") < sent("BSLBR"));
  REQUIRE(sent("BSLBRC") < sent("BSLBR"));
  REQUIRE(sent("BSLMBRC") <= sent("BSLBRC"));
  // RLE without a rectangle scans every pixel of the region; MBR before RLE scans far fewer
  auto scanned = [&](const char* name) {
    std::uint64_t s = 0;
    for (const auto& p :
         run_in_process(method_by_name(name), scene, VisibilityOrder::uniform(2, true)).processors)
      for (const auto& st : p.stages)
        s += st.pack.scanned;
    return s;
  };
  REQUIRE(scanned("BSLMBRC") < scanned("BSLBRC"));
  REQUIRE(scanned("BSLBRC") < scanned("BSLC"));
}

TEST_CASE("the serial reference from sparse subimages equals the dense one bit for bit",
          "[methods][sparse]") {
  const int n = 8;
  const auto scene = random_blob_scene(67, 45, n, 19);
  std::vector<SparseSubimage> sparse;
  sparse.reserve(scene.size());
  for (const Image& im : scene)
    sparse.push_back(SparseSubimage::from_image(im));
  for (const bool low_in_front : {true, false}) {
    const std::vector<int> order = rank_order(low_in_front)(CompositingTree::standard(n))
                                       .front_to_back(CompositingTree::standard(n));
    const Image dense = composite_reference(scene, order),
                streamed = composite_reference(sparse, order);
    REQUIRE(dense.count_nonblank() > 0);
    CHECK(dense.pixels() == streamed.pixels());
    // and it follows the order: the reverse one composites another image
    std::vector<int> reverse(order.rbegin(), order.rend());
    CHECK_FALSE(composite_reference(sparse, reverse).pixels() == dense.pixels());
  }
}

TEST_CASE("method names: the study's aliases in any case, and a suggestion for a near miss",
          "[methods][bad-input]") {
  CHECK(method_by_name("bslmbrc").name == "BSLMBRC");
  CHECK(method_by_name("BsLbR-Zlib").name == "BSLBR-zlib");
  CHECK(method_by_name("bslmbrc").rect == method_by_name("BSLMBRC").rect);
  REQUIRE_THROWS_WITH(method_by_name("BSLMRBC"),
                      Catch::Contains("unknown method 'BSLMRBC': did you mean BSLMBRC? expected"));
  REQUIRE_THROWS_WITH(method_by_name("BSBR"),
                      Catch::Contains("unknown method 'BSBR': expected")); // BS and BSLBR tie
  REQUIRE_THROWS_WITH(method_by_name("teapot"), !Catch::Contains("did you mean"));
}
