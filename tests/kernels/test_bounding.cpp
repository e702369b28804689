#include "compositing/bounding.hpp"
#include "compositing/footprint.hpp"
#include "compositing/sparse_image.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>

using namespace sortlast;

TEST_CASE("BR and MBR match a brute-force scan of every pixel", "[bounding]") {
  SplitMix64 rng(21);
  for (int i = 0; i < 200; ++i) {
    const double density = (i % 4 == 0) ? 0.0005 : rng.uniform() * 0.2;
    const Image im = random_sparse(53, 47, density, 100 + static_cast<std::uint64_t>(i));
    const Region region = (i % 3 == 0) ? Region::whole(53, 47) : naive::random_region(rng, 53, 47);
    WorkCounters c;
    const RowSpans mbr = compute_mbr(im, region, c);
    for (int y = 0; y < im.height(); ++y) {
      if (!region.contains_row(y)) {
        REQUIRE(mbr[y].empty());
        continue;
      }
      const Rect row_br = naive::br(im, Region{region.x0, region.x1, y, 1, 1});
      REQUIRE(mbr[y].x0 == (row_br.empty() ? 0 : row_br.x0));
      REQUIRE(mbr[y].x1 == (row_br.empty() ? 0 : row_br.x1));
    }
    REQUIRE(c.scanned <= static_cast<std::uint64_t>(region.area()));
    WorkCounters c2;
    REQUIRE(compute_br(im, region, c2) == naive::br(im, region));
    REQUIRE(c2.scanned == c.scanned);
  }
}

TEST_CASE("scan_row counts each examined pixel once", "[bounding]") {
  Image im(10, 1);
  WorkCounters c;
  REQUIRE(scan_row(im.row(0), 0, 10, c).empty());
  REQUIRE(c.scanned == 10); // a blank row is scanned whole
  im.at(4, 0) = Pixel{0.1f, 0.1f, 0.1f, 0.5f};
  c = {};
  const Span s = scan_row(im.row(0), 0, 10, c);
  REQUIRE((s.x0 == 4 && s.x1 == 5));
  REQUIRE(c.scanned == 10); // single pixel: left scan reaches it, right scan stops beside it
  for (int x = 0; x < 10; ++x)
    im.at(x, 0) = Pixel{0.1f, 0.1f, 0.1f, 0.5f};
  c = {};
  scan_row(im.row(0), 0, 10, c);
  REQUIRE(c.scanned == 2); // a dense row: one pixel from each end
}

TEST_CASE("footprints cover exactly the region pixels the rectangle mode keeps", "[bounding]") {
  SplitMix64 rng(22);
  for (int i = 0; i < 200; ++i) {
    const Image im =
        random_sparse(40, 33, rng.uniform() * 0.1, 300 + static_cast<std::uint64_t>(i));
    WorkCounters c;
    const RowSpans mbr = compute_mbr(im, Region::whole(40, 33), c);
    const Rect br = hull(mbr, Region::whole(40, 33));
    const Region region = naive::random_region(rng, 40, 33);
    for (RectMode mode : {RectMode::None, RectMode::Single, RectMode::Multiple}) {
      const Footprint f = make_footprint(region, mode, br, mbr);
      const auto xy = naive::expand(f);
      REQUIRE(xy.size() == f.pixels);
      std::uint64_t nonblank_in_region = 0, nonblank_in_footprint = 0;
      for (int j = 0; j < region.rows; ++j)
        for (int x = region.x0; x < region.x1; ++x)
          nonblank_in_region += !is_blank(im.at(x, region.row_y(j)));
      for (const auto& [x, y] : xy) {
        REQUIRE(region.contains(x, y));
        nonblank_in_footprint += !is_blank(im.at(x, y));
        if (mode == RectMode::Single) REQUIRE((x >= br.x0 && x < br.x1 && y >= br.y0 && y < br.y1));
        if (mode == RectMode::Multiple) REQUIRE((x >= mbr[y].x0 && x < mbr[y].x1));
      }
      // no non-blank pixel of the region is ever left out
      REQUIRE(nonblank_in_footprint == nonblank_in_region);
      if (mode == RectMode::None) REQUIRE(f.pixels == static_cast<std::uint64_t>(region.area()));
    }
  }
}

TEST_CASE("the MBR scan of a sparse subimage equals the dense scan, counters included",
          "[bounding]") {
  for (double density : {0.0, 0.002, 0.05, 0.5, 1.0})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Image im = random_sparse(53, 41, density, seed);
      WorkCounters dense, sparse;
      const RowSpans a = compute_mbr(im, Region::whole(53, 41), dense);
      const RowSpans b = SparseSubimage::from_image(im).scan_mbr(sparse);
      INFO("density " << density << " seed " << seed);
      REQUIRE(dense == sparse);
      for (int y = 0; y < 41; ++y) {
        REQUIRE(a[y].x0 == b[y].x0);
        REQUIRE(a[y].x1 == b[y].x1);
      }
    }
  // one non-blank pixel per row, at the ends and in the middle: the first == last case
  Image im(9, 3);
  im.at(0, 0) = {0.1f, 0, 0, 0.5f};
  im.at(8, 1) = {0.1f, 0, 0, 0.5f};
  im.at(4, 2) = {0.1f, 0, 0, 0.5f};
  WorkCounters dense, sparse;
  compute_mbr(im, Region::whole(9, 3), dense);
  SparseSubimage::from_image(im).scan_mbr(sparse);
  REQUIRE(dense == sparse);
  REQUIRE(dense.scanned == 9 + 9 + 9);
}
