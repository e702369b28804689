#include "compositing/over.hpp"
#include "tests/support/naive.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

using namespace sortlast;

namespace {
std::vector<Pixel> random_pixels(std::size_t n, std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Pixel> v(n);
  for (Pixel& p : v)
    p = random_pixel(rng, rng.uniform());
  return v;
}
// One over in float rounds at most three times per component (1 - a, product, sum), all
// values in [0, 1]: the distance to the exact double result is below 3 u.
constexpr double kOneOverTolerance = 3.0 / 16777216.0;
} // namespace

TEST_CASE("over_span matches the plain formula on random premultiplied pixels", "[over]") {
  const std::size_t n = 1031; // not a multiple of any vector width
  const auto front = random_pixels(n, 1), back = random_pixels(n, 2);
  std::vector<Pixel> out(n);
  over_span(front.data(), back.data(), out.data(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const PixelD want = naive::over_d(naive::to_d(front[i]), naive::to_d(back[i]));
    const PixelD got = naive::to_d(out[i]);
    for (int c = 0; c < 4; ++c)
      REQUIRE(std::fabs(got[c] - want[c]) <= kOneOverTolerance);
  }
}

TEST_CASE("composite_span honours the depth order", "[over]") {
  // Oracle: the formula out = front + (1 - front.a) back in double, pixel by pixel, with the
  // received pixel in front or behind as asked; not the kernel's over().
  const std::size_t n = 257;
  const auto local0 = random_pixels(n, 3), received = random_pixels(n, 4);
  auto in_front = local0, behind = local0;
  composite_span(in_front.data(), received.data(), n, Depth::ReceivedInFront);
  composite_span(behind.data(), received.data(), n, Depth::ReceivedBehind);
  std::size_t far_apart = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const PixelD l = naive::to_d(local0[i]), r = naive::to_d(received[i]);
    const PixelD want_front = naive::over_d(r, l), want_behind = naive::over_d(l, r);
    for (int c = 0; c < 4; ++c) {
      REQUIRE(std::fabs(naive::to_d(in_front[i])[c] - want_front[c]) <= kOneOverTolerance);
      REQUIRE(std::fabs(naive::to_d(behind[i])[c] - want_behind[c]) <= kOneOverTolerance);
    }
    // over is not commutative: the two orders are told apart well beyond the rounding
    double d = 0;
    for (int c = 0; c < 4; ++c)
      d = std::max(d, std::fabs(want_front[c] - want_behind[c]));
    far_apart += d > 100 * kOneOverTolerance;
  }
  REQUIRE(far_apart > n / 2);
}

TEST_CASE("an opaque front hides the back exactly", "[over][numerics]") {
  SplitMix64 rng(5);
  for (int i = 0; i < 1000; ++i) {
    const Pixel front = random_pixel(rng, 1.0f), back = random_pixel(rng, rng.uniform());
    REQUIRE(over(front, back) == front);
  }
}

TEST_CASE("blank pixels are the identity of over, exactly", "[over][numerics]") {
  SplitMix64 rng(6);
  const Pixel blank{};
  for (int i = 0; i < 1000; ++i) {
    const Pixel p = random_pixel(rng, rng.uniform());
    REQUIRE(over(blank, p) == p);
    REQUIRE(over(p, blank) == p);
  }
}

TEST_CASE("tiny and denormal alpha give finite results", "[over][numerics]") {
  const float tiny[] = {1e-30f, 1e-38f, 1e-40f /* denormal */, 1e-45f /* smallest denormal */};
  for (float a : tiny) {
    const Pixel f{a, a, a, a};
    Pixel acc{};
    for (int i = 0; i < 10000; ++i)
      acc = over(acc, f);
    REQUIRE(std::isfinite(acc.r));
    REQUIRE(std::isfinite(acc.a));
    REQUIRE(acc.a >= 0.0f);
    REQUIRE(acc.a <= 1.0f);
    REQUIRE(acc.r <= acc.a * (1.0f + kPremultipliedSlack));
    const Pixel z = over(f, Pixel{0.5f, 0.5f, 0.5f, 1.0f});
    REQUIRE(std::isfinite(z.r));
    REQUIRE(z.a == Approx(1.0f));
  }
}
