#include "compositing/region.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>
#include <set>

using namespace sortlast;

namespace {
std::set<std::pair<int, int>> cells(const Rect& r) {
  std::set<std::pair<int, int>> s;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      s.emplace(x, y);
  return s;
}
std::set<std::pair<int, int>> cells(const Region& r) {
  std::set<std::pair<int, int>> s;
  for (int j = 0; j < r.rows; ++j)
    for (int x = r.x0; x < r.x1; ++x)
      s.emplace(x, r.row_y(j));
  return s;
}
Rect random_rect(SplitMix64& rng) {
  const int x0 = static_cast<int>(rng.next() % 20) - 2, y0 = static_cast<int>(rng.next() % 20) - 2;
  return {x0, y0, x0 + static_cast<int>(rng.next() % 12) - 1,
          y0 + static_cast<int>(rng.next() % 12) - 1};
}
} // namespace

TEST_CASE("rect intersect and unite agree with cell sets", "[region]") {
  SplitMix64 rng(11);
  for (int i = 0; i < 2000; ++i) {
    const Rect a = random_rect(rng), b = random_rect(rng);
    const auto ca = cells(a), cb = cells(b);
    std::set<std::pair<int, int>> both;
    for (const auto& c : ca)
      if (cb.count(c)) both.insert(c);
    REQUIRE(cells(intersect(a, b)) == both);
    // unite is the hull: it contains both and is the smallest rectangle that does
    const Rect u = unite(a, b);
    for (const auto& c : ca)
      REQUIRE(cells(u).count(c) == 1);
    for (const auto& c : cb)
      REQUIRE(cells(u).count(c) == 1);
    if (!a.empty() && !b.empty()) {
      REQUIRE(u.x0 == std::min(a.x0, b.x0));
      REQUIRE(u.y1 == std::max(a.y1, b.y1));
    }
    REQUIRE(u.area() >= std::max(a.area(), b.area()));
  }
}

TEST_CASE("region splits partition the region", "[region]") {
  SplitMix64 rng(12);
  for (int i = 0; i < 500; ++i) {
    const Region r = naive::random_region(rng, 37, 41);
    Region a, b;
    for (int mode = 0; mode < 3; ++mode) {
      if (mode < 2)
        split_block(r, mode, a, b);
      else
        split_interleaved(r, a, b);
      const auto cr = cells(r), ca = cells(a), cb = cells(b);
      REQUIRE(ca.size() + cb.size() == cr.size());
      std::set<std::pair<int, int>> u = ca;
      u.insert(cb.begin(), cb.end());
      REQUIRE(u == cr);
      // halves: sizes differ by at most one column or row
      REQUIRE(std::llabs(a.area() - b.area()) <= std::max<std::int64_t>(r.width(), r.rows));
      for (const auto& [x, y] : ca)
        REQUIRE(a.contains(x, y));
    }
  }
}

TEST_CASE("row_range finds exactly the rows inside a band", "[region]") {
  SplitMix64 rng(13);
  for (int i = 0; i < 2000; ++i) {
    const Region r = naive::random_region(rng, 10, 60);
    const int y0 = static_cast<int>(rng.next() % 70) - 5,
              y1 = y0 + static_cast<int>(rng.next() % 40) - 3;
    int j0, j1;
    r.row_range(y0, y1, j0, j1);
    for (int j = 0; j < r.rows; ++j) {
      const bool inside = r.row_y(j) >= y0 && r.row_y(j) < y1;
      REQUIRE(inside == (j >= j0 && j < j1));
    }
  }
}
