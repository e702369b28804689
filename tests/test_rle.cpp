#include "naive.hpp"
#include "rle.hpp"

#include <catch2/catch.hpp>

using namespace sortlast;

namespace {
// The obvious encoder: list the footprint's pixels, then cut runs.
RleStream naive_encode(const Image& im, const Footprint& f) {
  RleStream s;
  RunHeader run;
  for (const auto& [x, y] : naive::expand(f)) {
    const Pixel& p = im.at(x, y);
    if (is_blank(p)) {
      if (run.nonblank) {
        s.runs.push_back(run);
        run = {};
      }
      run.blank++;
    } else {
      run.nonblank++;
      s.pixels.push_back(p);
    }
  }
  if (run.blank || run.nonblank) s.runs.push_back(run);
  return s;
}

Footprint whole_rows(int w, int h) {
  return make_footprint(Region::whole(w, h), RectMode::None, Rect{}, RowSpans(h));
}

void require_same(const RleStream& a, const RleStream& b) {
  REQUIRE(a.runs.size() == b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    REQUIRE(a.runs[i].blank == b.runs[i].blank);
    REQUIRE(a.runs[i].nonblank == b.runs[i].nonblank);
  }
  REQUIRE(a.pixels == b.pixels);
}
} // namespace

TEST_CASE("RLE encode matches the obvious encoder on random sparse images", "[rle]") {
  SplitMix64 rng(31);
  for (int i = 0; i < 150; ++i) {
    const Image im =
        random_sparse(61, 29, rng.uniform() * 0.6, 400 + static_cast<std::uint64_t>(i));
    WorkCounters c;
    const RowSpans mbr = compute_mbr(im, Region::whole(61, 29), c);
    const Rect br = hull(mbr, Region::whole(61, 29));
    const Region region = naive::random_region(rng, 61, 29);
    for (RectMode mode : {RectMode::None, RectMode::Single, RectMode::Multiple}) {
      const Footprint f = make_footprint(region, mode, br, mbr);
      WorkCounters ec;
      const RleStream s = rle_encode(im, f, ec);
      require_same(s, naive_encode(im, f));
      REQUIRE(ec.scanned == f.pixels);
      REQUIRE(ec.copied == s.pixels.size());
      REQUIRE(ec.runs_encoded == s.runs.size());
      REQUIRE(ec.bytes_produced == s.bytes());
      REQUIRE(s.bytes() <= rle_worst_case_bytes(f.pixels));
    }
  }
}

TEST_CASE("RLE decode-and-composite equals expanding then compositing", "[rle]") {
  SplitMix64 rng(32);
  for (int i = 0; i < 100; ++i) {
    const Image sender =
        random_sparse(45, 38, rng.uniform() * 0.5, 500 + static_cast<std::uint64_t>(i));
    const Image local0 = random_sparse(45, 38, 0.3, 600 + static_cast<std::uint64_t>(i));
    const Region region = naive::random_region(rng, 45, 38);
    const Footprint f = make_footprint(region, RectMode::None, Rect{}, RowSpans(38));
    WorkCounters c;
    const RleStream s = rle_encode(sender, f, c);
    for (Depth d : {Depth::ReceivedInFront, Depth::ReceivedBehind}) {
      Image got = local0, want = local0;
      WorkCounters dc;
      rle_decode_composite(s, f, got, d, dc);
      for (const auto& [x, y] : naive::expand(f)) {
        const Pixel& r = sender.at(x, y);
        want.at(x, y) =
            d == Depth::ReceivedInFront ? over(r, want.at(x, y)) : over(want.at(x, y), r);
      }
      REQUIRE(got.pixels() == want.pixels());
      REQUIRE(dc.composited == s.pixels.size());
      REQUIRE(dc.runs_decoded == s.runs.size());
    }
  }
}

TEST_CASE("RLE sizes: dense is the worst case, alternating the worst per useful pixel", "[rle]") {
  for (int n : {1, 2, 3, 7, 64, 1000, 1001}) {
    Image dense(n, 1), alternating(n, 1), blank(n, 1);
    for (int x = 0; x < n; ++x) {
      dense.at(x, 0) = Pixel{0.2f, 0.2f, 0.2f, 0.5f};
      if (x % 2 == 0) alternating.at(x, 0) = Pixel{0.2f, 0.2f, 0.2f, 0.5f};
    }
    const Footprint f = whole_rows(n, 1);
    WorkCounters c;
    const auto N = static_cast<std::uint64_t>(n);
    REQUIRE(rle_encode(dense, f, c).bytes() == 16 * N + 8);
    REQUIRE(rle_worst_case_bytes(N) == 16 * N + 8);
    const RleStream alt = rle_encode(alternating, f, c);
    REQUIRE(alt.bytes() == rle_alternating_bytes(N));
    REQUIRE(alt.bytes() == 24 * ((N + 1) / 2) + (N % 2 == 0 ? 8 : 0));
    REQUIRE(alt.bytes() <= rle_worst_case_bytes(N));
    REQUIRE(rle_encode(blank, f, c).bytes() == 8);
  }
  const Footprint empty;
  WorkCounters c;
  REQUIRE(rle_encode(Image(4, 4), empty, c).bytes() == 0);
  REQUIRE(rle_worst_case_bytes(0) == 0);
}

TEST_CASE("RLE runs cross row boundaries of the footprint", "[rle]") {
  Image im(4, 3);
  im.at(3, 0) = Pixel{0.1f, 0.1f, 0.1f, 0.2f};
  im.at(0, 1) = Pixel{0.1f, 0.1f, 0.1f, 0.2f};
  WorkCounters c;
  const RleStream s = rle_encode(im, whole_rows(4, 3), c);
  REQUIRE(s.runs.size() == 2); // (3 blank, 2 non-blank across the row end), (7 blank, 0)
  REQUIRE(s.runs[0].blank == 3);
  REQUIRE(s.runs[0].nonblank == 2);
  REQUIRE(s.runs[1].blank == 7);
  REQUIRE(s.runs[1].nonblank == 0);
}

TEST_CASE("RLE serialise and parse round-trip", "[rle]") {
  const Image im = random_sparse(70, 20, 0.3, 77);
  const Footprint f = whole_rows(70, 20);
  WorkCounters c;
  const RleStream s = rle_encode(im, f, c);
  const auto bytes = rle_serialize(s);
  REQUIRE(bytes.size() == s.bytes());
  require_same(rle_parse(bytes.data(), bytes.size()), s);
}
