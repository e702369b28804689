// Stiff and extreme cases: many layers, tiny alpha, odd and huge screens, degenerate images.
#include "inprocess.hpp"
#include "naive.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>

using namespace sortlast;

namespace {
void require_matches_reference(const std::vector<Image>& scene, const Method& m,
                               const VisibilityOrder& order) {
  const int n = static_cast<int>(scene.size());
  const auto ftb = order.front_to_back(n);
  const InProcessResult r = run_in_process(m, scene, order);
  const double bound = over_error_bound(n);
  const double err_double =
      max_abs_difference(r.final_image, composite_reference_double(scene, ftb));
  const double err_linear = max_abs_difference(r.final_image, composite_reference(scene, ftb));
  INFO(fmt::format("{} n={} {}x{}: error vs double {:.3e}, vs linear float {:.3e}, bound {:.3e}",
                   m.name, n, scene[0].width(), scene[0].height(), err_double, err_linear, bound));
  REQUIRE(err_double <= bound);
  REQUIRE(err_linear <= 2 * bound); // reassociation: tree order against linear order
  for (const Pixel& p : r.final_image.pixels())
    REQUIRE(pixel_problem(p) == nullptr);
}

std::vector<Image> layered(int w, int h, int n, std::uint64_t seed) {
  std::vector<Image> scene;
  for (int i = 0; i < n; ++i)
    scene.push_back(random_sparse(w, h, 1.0, seed + static_cast<std::uint64_t>(i), 0.01f, 0.99f));
  return scene;
}
} // namespace

TEST_CASE("64 layers of alpha in [0.01, 0.99] stay within gamma_3n of the exact result",
          "[numerics]") {
  const auto scene = layered(24, 20, 64, 10);
  for (const Method& m : all_methods())
    require_matches_reference(scene, m, VisibilityOrder::uniform(6, true));
}

TEST_CASE("1024 layers of alpha in [0.01, 0.99] stay within gamma_3n of the exact result",
          "[numerics]") {
  const auto scene = layered(8, 8, 1024, 20);
  // the screen has fewer rows and columns than processors: most final regions are empty
  for (const Method& m : all_methods())
    require_matches_reference(scene, m, VisibilityOrder::uniform(10, false));
}

TEST_CASE("1024 layers of alpha 1e-30 and denormals give finite, valid pixels", "[numerics]") {
  std::vector<Image> scene;
  for (int i = 0; i < 1024; ++i) {
    Image im(4, 4);
    const float a = (i % 2) ? 1e-30f : 1e-42f; // 1e-42 is denormal in float
    for (Pixel& p : im.pixels())
      p = {a * 0.5f, a * 0.25f, 0.0f, a};
    scene.push_back(std::move(im));
  }
  require_matches_reference(scene, method_by_name("BSLMBRC"), VisibilityOrder::uniform(10, true));
  require_matches_reference(scene, method_by_name("BS"), VisibilityOrder::uniform(10, true));
}

TEST_CASE("screens 1x1, 1xN, Nx1 and 509x503 work for every method", "[numerics]") {
  const std::pair<int, int> sizes[] = {{1, 1}, {1, 77}, {77, 1}, {509, 503}};
  for (const auto& [w, h] : sizes)
    for (const Method& m : all_methods()) {
      const auto scene = random_blob_scene(w, h, 8, static_cast<std::uint64_t>(w * 1000 + h));
      require_matches_reference(scene, m, VisibilityOrder::uniform(3, true));
    }
}

TEST_CASE("a 4096x4096 screen composites correctly", "[numerics][large]") {
  const auto scene = random_blob_scene(4096, 4096, 2, 4096);
  for (const char* name : {"BS", "BSLMBRC"})
    require_matches_reference(scene, method_by_name(name), VisibilityOrder::uniform(1, false));
}

TEST_CASE("all-blank, all-dense, single-pixel and alternating images", "[numerics]") {
  const int w = 33, h = 17, n = 8;
  auto make = [&](auto&& fill) {
    std::vector<Image> scene;
    SplitMix64 rng(fill(-1, -1) ? 1 : 2);
    for (int i = 0; i < n; ++i) {
      Image im(w, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (fill(x + i, y)) im.at(x, y) = random_pixel(rng, rng.uniform(0.01f, 1.0f));
      scene.push_back(std::move(im));
    }
    return scene;
  };
  const std::vector<std::vector<Image>> scenes = {
      make([](int, int) { return false; }),                 // all blank
      make([](int, int) { return true; }),                  // all dense
      make([](int x, int y) { return x == 20 && y == 9; }), // one pixel (per layer)
      make([](int x, int y) { return (x + y) % 2 == 0; }),  // checkerboard, shifted per layer
  };
  for (const auto& scene : scenes)
    for (const Method& m : all_methods())
      require_matches_reference(scene, m, VisibilityOrder::uniform(3, true));
}
