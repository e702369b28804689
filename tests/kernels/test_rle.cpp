#include "compositing/codecs/rle.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

using namespace sortlast;

namespace {
// A decoder written from the format description in rle.hpp, on the serialised bytes: runs of
// (uint32 blank count, uint32 non-blank count, little-endian) each followed by its non-blank
// pixels as four floats r, g, b, a. Returns the footprint's pixels in walking order (blanks as
// the zero pixel) and checks the stream is the canonical one: no empty run, a run after the
// first starts with a blank, a run before the last ends with a non-blank.
std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t{b[at]} | std::uint32_t{b[at + 1]} << 8 | std::uint32_t{b[at + 2]} << 16 |
         std::uint32_t{b[at + 3]} << 24;
}
std::vector<Pixel> decode_from_description(const std::vector<std::uint8_t>& bytes,
                                           std::size_t& runs) {
  std::vector<Pixel> out;
  std::size_t at = 0;
  runs = 0;
  while (at < bytes.size()) {
    REQUIRE(bytes.size() - at >= 8);
    const std::uint32_t blank = le32(bytes, at), nonblank = le32(bytes, at + 4);
    at += 8;
    REQUIRE(blank + nonblank > 0);
    if (runs > 0) REQUIRE(blank > 0);
    out.resize(out.size() + blank, Pixel{});
    for (std::uint32_t i = 0; i < nonblank; ++i) {
      REQUIRE(bytes.size() - at >= 16);
      float c[4];
      std::memcpy(c, bytes.data() + at, 16);
      at += 16;
      out.push_back(Pixel{c[0], c[1], c[2], c[3]});
    }
    ++runs;
    const bool last = at == bytes.size();
    if (!last) REQUIRE(nonblank > 0);
  }
  return out;
}

// The image's pixels over the footprint, by walking every row segment pixel by pixel.
void require_decodes_to_image(const std::vector<std::uint8_t>& bytes, const Image& im,
                              const Footprint& f) {
  std::size_t runs = 0;
  const std::vector<Pixel> got = decode_from_description(bytes, runs);
  const auto xy = naive::expand(f);
  REQUIRE(got.size() == xy.size());
  std::size_t nonblank = 0;
  for (std::size_t i = 0; i < xy.size(); ++i) {
    const Pixel& want = im.at(xy[i].first, xy[i].second);
    INFO("pixel " << i << " at (" << xy[i].first << ", " << xy[i].second << ")");
    if (want.a == 0.0f) {
      REQUIRE(got[i].a == 0.0f);
    } else {
      REQUIRE(got[i] == want);
      ++nonblank;
    }
  }
  REQUIRE(bytes.size() == 8 * runs + 16 * nonblank);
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

TEST_CASE("RLE streams decode, by the format description, to the footprint's pixels", "[rle]") {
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
      const std::vector<std::uint8_t> bytes = rle_serialize(s);
      require_decodes_to_image(bytes, im, f);
      REQUIRE(ec.scanned == f.pixels);
      REQUIRE(ec.bytes_produced == bytes.size());
      REQUIRE(bytes.size() <= rle_worst_case_bytes(f.pixels));
    }
  }
}

TEST_CASE("RLE of long runs: counts past 16 bits are kept whole", "[rle]") {
  // on 484 x 281 = 136004 pixels walked row after row: 70000 blanks, 3 non-blank, 66000
  // blanks, 1 non-blank (the last pixel)
  Image im(484, 281);
  for (int i : {70000, 70001, 70002, 136003})
    im.at(i % 484, i / 484) = Pixel{0.25f, 0.5f, 0.125f, 0.75f};
  const Footprint f = whole_rows(484, 281);
  WorkCounters c;
  const auto bytes = rle_serialize(rle_encode(im, f, c));
  require_decodes_to_image(bytes, im, f);
  REQUIRE(le32(bytes, 0) == 70000);
  REQUIRE(le32(bytes, 4) == 3);
  REQUIRE(le32(bytes, 8 + 3 * 16) == 66000);
  REQUIRE(le32(bytes, 8 + 3 * 16 + 4) == 1);
  REQUIRE(bytes.size() == 2 * 8 + 4 * 16);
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
      Image got = local0;
      WorkCounters dc;
      rle_decode_composite(s, f, got, d, dc);
      // oracle: the over formula in double on every footprint pixel, the rest untouched
      std::vector<bool> in_footprint(got.area(), false);
      for (const auto& [x, y] : naive::expand(f)) {
        in_footprint[static_cast<std::size_t>(y) * 45 + x] = true;
        const PixelD r = naive::to_d(sender.at(x, y)), l = naive::to_d(local0.at(x, y));
        const PixelD want = d == Depth::ReceivedInFront ? naive::over_d(r, l) : naive::over_d(l, r);
        for (int c = 0; c < 4; ++c)
          REQUIRE(std::fabs(naive::to_d(got.at(x, y))[c] - want[c]) <= 3.0 / 16777216.0);
      }
      for (int y = 0; y < 38; ++y)
        for (int x = 0; x < 45; ++x)
          if (!in_footprint[static_cast<std::size_t>(y) * 45 + x])
            REQUIRE(got.at(x, y) == local0.at(x, y));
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
  require_decodes_to_image(bytes, im, f);
  require_same(rle_parse(bytes.data(), bytes.size()), s);
}
