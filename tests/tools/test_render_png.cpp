// `sortlast render --png`: the file, decoded with libpng, against the image composited here from
// the same subimages: a per-pixel loop of the over formula in double, front to back in the view's
// order, then over the scene's background and rounded to 8 bits.
#include "tests/support/naive.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <png.h>
#include <vector>

using sortlast::testing::TempDir;
namespace app = sortlast::app;

TEST_CASE("render --png: the decoded pixels are the composited image over the background",
          "[render][png]") {
  const TempDir dir("render-png");
  const int n = 4, w = 56, h = 40;
  const std::string toml = dir.write(
      "r.toml", fmt::format("[scene]\nvolume = \"blobs\"\nsize = [32, 32, 32]\nscreen = [{}, {}]\n"
                            "views = 3\nbackground = [0.2, 0.6, 0.9]\n[run]\nn = [{}]\n",
                            w, h, n));
  const std::string png = dir.file("out.png");
  REQUIRE(std::system(fmt::format("{} render {} --n {} --view 1 --png {} --cache-dir {} > {} 2>&1",
                                  SORTLAST_PROGRAM, toml, n, png, dir.file("cache"),
                                  dir.file("render.log"))
                          .c_str()) == 0);

  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&img, png.c_str()) != 0);
  REQUIRE(img.width == static_cast<png_uint_32>(w));
  REQUIRE(img.height == static_cast<png_uint_32>(h));
  img.format = PNG_FORMAT_RGB;
  std::vector<png_byte> rgb(PNG_IMAGE_SIZE(img));
  REQUIRE(png_image_finish_read(&img, nullptr, rgb.data(), 0, nullptr) != 0);

  const app::Scenario sc = app::load_scenario(toml);
  app::SceneRenderer renderer(sc.scene, {true, dir.file("cache")});
  const app::RenderedView v = renderer.render(n, 1);
  const std::vector<int> order = v.order.front_to_back(sortlast::CompositingTree::standard(n));
  REQUIRE(order.size() == static_cast<std::size_t>(n));
  std::vector<sortlast::Image> sub;
  for (const auto& s : v.subimages)
    sub.push_back(s.to_dense());
  const double bg[3] = {0.2, 0.6, 0.9};
  int worst = 0;
  std::size_t not_background = 0, exact = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      sortlast::PixelD acc{0, 0, 0, 0}; // what lies in front so far
      for (int r : order)
        acc = sortlast::naive::over_d(
            acc, sortlast::naive::to_d(sub[static_cast<std::size_t>(r)].at(x, y)));
      for (int c = 0; c < 3; ++c) {
        const double v8 = std::clamp(acc[c] + (1 - acc[3]) * bg[c], 0.0, 1.0) * 255;
        const int want = static_cast<int>(std::lround(v8));
        const int got = rgb[3 * (static_cast<std::size_t>(y) * w + x) + c];
        worst = std::max(worst, std::abs(got - want));
        exact += got == want;
      }
      not_background += acc[3] > 0.05;
    }
  INFO("largest difference " << worst << " of 255; " << exact << " of " << 3 * w * h
                             << " channels exact");
  // the float composite may round to the other side of a half: one level, and rarely
  REQUIRE(worst <= 1);
  REQUIRE(exact >= static_cast<std::size_t>(0.99 * 3 * w * h));
  // and the image is not the background alone: the comparison saw the scene
  REQUIRE(not_background > static_cast<std::size_t>(w * h / 20));
}
