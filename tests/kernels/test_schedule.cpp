#include "compositing/inprocess.hpp"
#include "compositing/schedules/binary_swap.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>

using namespace sortlast;

namespace {
const Splitting kSplittings[] = {Splitting::Block, Splitting::Interleaved};
}

TEST_CASE("every stage splits the pair's common region into kept and sent halves", "[schedule]") {
  for (Splitting sp : kSplittings)
    for (int n : {1, 2, 4, 8, 16, 64, 256}) {
      const BinarySwapSchedule s(sp, 67, 45, n, VisibilityOrder::uniform(8, true));
      for (int r = 0; r < n; ++r)
        for (int k = 1; k <= s.stages(); ++k) {
          const StageStep st = s.step(r, k);
          REQUIRE(st.partner == (r ^ (1 << (k - 1))));
          // both partners own the same region before the stage
          const Region& before = s.owned_after(r, k - 1);
          REQUIRE(before == s.owned_after(st.partner, k - 1));
          REQUIRE(st.kept.area() + st.sent.area() == before.area());
          REQUIRE(s.step(st.partner, k).sent == st.kept);
          // each partner sees the other on the opposite side
          REQUIRE(s.step(st.partner, k).partner_depth != st.partner_depth);
        }
    }
}

TEST_CASE("final regions tile the screen and interleaved rows are congruent to the rank mod n",
          "[schedule]") {
  for (Splitting sp : kSplittings)
    for (int n : {1, 2, 8, 64, 1024}) {
      const int w = 64, h = 96;
      const BinarySwapSchedule s(sp, w, h, n, VisibilityOrder::uniform(10, false));
      std::vector<int> count(static_cast<std::size_t>(w * h), 0);
      for (int r = 0; r < n; ++r) {
        const Region& f = s.final_region(r);
        for (int j = 0; j < f.rows; ++j)
          for (int x = f.x0; x < f.x1; ++x)
            count[static_cast<std::size_t>(f.row_y(j) * w + x)]++;
        if (sp == Splitting::Interleaved) {
          for (int j = 0; j < f.rows; ++j)
            REQUIRE(f.row_y(j) % n == r);
          REQUIRE(f.x0 == 0);
          REQUIRE(f.x1 == w);
        }
      }
      for (int c : count)
        REQUIRE(c == 1);
    }
}

TEST_CASE("block splitting alternates x and y and halves the area", "[schedule]") {
  const BinarySwapSchedule s(Splitting::Block, 512, 512, 64, VisibilityOrder::uniform(6, true));
  for (int k = 1; k <= 6; ++k) {
    const Region& r = s.owned_after(0, k);
    REQUIRE(r.area() == (512 * 512) >> k);
    REQUIRE(r.width() == 512 >> ((k + 1) / 2));
    REQUIRE(r.rows == 512 >> (k / 2));
  }
}

TEST_CASE("partner depth agrees with the front-to-back order", "[schedule]") {
  SplitMix64 rng(41);
  for (int trial = 0; trial < 50; ++trial) {
    const int s = static_cast<int>(rng.next() % 8);
    std::vector<bool> flags(static_cast<std::size_t>(s));
    for (std::size_t b = 0; b < flags.size(); ++b)
      flags[b] = (rng.next() & 1) != 0;
    const VisibilityOrder order(flags);
    const int n = 1 << s;
    const auto ftb = order.front_to_back(n);
    std::vector<int> position(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      position[static_cast<std::size_t>(ftb[static_cast<std::size_t>(i)])] = i;
    for (int r = 0; r < n; ++r)
      for (int b = 0; b < s; ++b) {
        const int p = r ^ (1 << b);
        const bool partner_in_front =
            position[static_cast<std::size_t>(p)] < position[static_cast<std::size_t>(r)];
        REQUIRE(partner_in_front == (order.partner_depth(r, b) == Depth::ReceivedInFront));
      }
  }
}

TEST_CASE("interleave/split round trip returns every pixel to its place", "[schedule]") {
  for (Splitting sp : kSplittings) {
    const int n = 16, w = 37, h = 53;
    const Image original = random_sparse(w, h, 1.0, 99);
    // Processor r holds the original only in its final region; everything else blank. Binary
    // swap then only moves pixels (blank over x == x exactly), so the gather must give back
    // the original bit for bit.
    const BinarySwapSchedule s(sp, w, h, n, VisibilityOrder::uniform(4, true));
    std::vector<Image> parts(static_cast<std::size_t>(n), Image(w, h));
    for (int r = 0; r < n; ++r) {
      const Region& f = s.final_region(r);
      for (int j = 0; j < f.rows; ++j)
        for (int x = f.x0; x < f.x1; ++x)
          parts[static_cast<std::size_t>((r * 7) % n)].at(x, f.row_y(j)) =
              original.at(x, f.row_y(j));
    }
    for (const Method& m : all_methods()) {
      if (m.schedule != s.name()) continue;
      const InProcessResult res = run_in_process(m, parts, VisibilityOrder::uniform(4, true));
      REQUIRE(res.final_image.pixels() == original.pixels());
    }
  }
}
