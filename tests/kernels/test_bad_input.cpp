// Bad input must give a clear error naming what is wrong: never a crash or out-of-bounds read.
#include "compositing/inprocess.hpp"
#include "compositing/schedules/binary_swap.hpp"
#include "compositing/sparse_image.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <limits>

using namespace sortlast;
using Catch::Matchers::Contains;

namespace {
std::vector<Image> scene_with(int bad_rank, int x, int y, Pixel p) {
  auto scene = random_blob_scene(16, 16, 4, 1);
  scene[static_cast<std::size_t>(bad_rank)].at(x, y) = p;
  return scene;
}
void require_rejected(const Pixel& p, const char* what) {
  const auto scene = scene_with(2, 3, 5, p);
  REQUIRE_THROWS_WITH(
      run_in_process(method_by_name("BS"), scene, VisibilityOrder::uniform(2, true)),
      Contains("subimage 2") && Contains("pixel (3, 5)") && Contains(what));
}
} // namespace

TEST_CASE("invalid pixels are rejected with their place and rule", "[bad-input]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  require_rejected({nan, 0, 0, 0.5f}, "NaN or infinite");
  require_rejected({0, 0, 0, inf}, "NaN or infinite");
  require_rejected({0, 0, 0, 1.5f}, "alpha is outside [0, 1]");
  require_rejected({0, 0, 0, -0.1f}, "alpha is outside [0, 1]");
  require_rejected({0.6f, 0, 0, 0.5f}, "not premultiplied");
  require_rejected({-0.1f, 0, 0, 0.5f}, "negative");
}

TEST_CASE("binary swap needs a power of two", "[bad-input]") {
  for (int n : {0, 3, 6, 12, 100}) {
    REQUIRE_THROWS_WITH(
        BinarySwapSchedule(Splitting::Block, 8, 8, n, VisibilityOrder::uniform(8, true)),
        Contains("n = 2^s") && Contains(std::to_string(n)));
  }
  const std::vector<Image> six(6, Image(8, 8));
  REQUIRE_THROWS_WITH(
      run_in_process(method_by_name("BSLC"), six, VisibilityOrder::uniform(3, true)),
      Contains("got n = 6"));
}

TEST_CASE("a schedule that does not allow n says so", "[bad-input]") {
  const std::vector<Image> six(6, Image(8, 8));
  REQUIRE_THROWS_WITH(run_in_process(method_by_name("radixk4x4-BR-raw"), six, rank_order()),
                      Contains("product is 16, n = 6"));
  REQUIRE_THROWS_WITH(run_in_process(method_by_name("radixk4x1-BR-raw"), six, rank_order()),
                      Contains("every k >= 2"));
  REQUIRE_THROWS_WITH(run_in_process(method_by_name("swap7-BR-raw"), six, rank_order()),
                      Contains("unknown schedule 'swap7'") && Contains("23swap"));
  // codec names are case-sensitive: LZ4, not lz4
  REQUIRE_THROWS_WITH(method_by_name("23swap-BR-lz4"), Contains("codec raw, RLE, zlib or LZ4"));
  REQUIRE_THROWS_WITH(method_by_name("23swap-XBR-raw"), Contains("rect none, BR"));
}

TEST_CASE("mismatched sizes and unknown names are rejected", "[bad-input]") {
  std::vector<Image> scene(2, Image(8, 8));
  scene[1] = Image(8, 9);
  REQUIRE_THROWS_WITH(
      run_in_process(method_by_name("BS"), scene, VisibilityOrder::uniform(1, true)),
      Contains("subimage 1") && Contains("8 x 9"));
  REQUIRE_THROWS_WITH(method_by_name("BSX"),
                      Contains("unknown method 'BSX'") && Contains("BSLMBRC"));
  REQUIRE_THROWS_WITH(Image(0, 5), Contains("[1, 16384]"));
  REQUIRE_THROWS_WITH(Image(16385, 1), Contains("[1, 16384]"));
}

TEST_CASE("truncated RLE streams are rejected at every cut", "[bad-input][rle]") {
  const Image im = random_sparse(30, 7, 0.4, 5);
  const Footprint f = make_footprint(Region::whole(30, 7), RectMode::None, Rect{}, RowSpans(7));
  WorkCounters c;
  const RleStream s = rle_encode(im, f, c);
  const auto bytes = rle_serialize(s);
  std::size_t rejected_by_parse = 0, rejected_by_decode = 0;
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    // a copy of exactly `cut` bytes, so ASan catches any read past its end
    const std::vector<std::uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<long>(cut));
    RleStream parsed;
    try {
      parsed = rle_parse(prefix.data(), prefix.size());
    } catch (const std::runtime_error& e) {
      REQUIRE_THAT(e.what(), Contains("RLE stream"));
      ++rejected_by_parse;
      continue;
    }
    // a cut on a run boundary parses, but then covers too few pixels
    Image local = random_sparse(30, 7, 0.5, 6);
    const Image before = local;
    REQUIRE_THROWS_WITH(rle_decode_composite(parsed, f, local, Depth::ReceivedBehind, c),
                        Contains("RLE stream") && Contains("cover"));
    REQUIRE(local.pixels() == before.pixels()); // nothing half-written
    ++rejected_by_decode;
  }
  REQUIRE(rejected_by_parse + rejected_by_decode == bytes.size());
  REQUIRE(rejected_by_parse > 0);
}

TEST_CASE("corrupt RLE streams are rejected", "[bad-input][rle]") {
  const Image im = random_sparse(30, 7, 0.4, 5);
  const Footprint f = make_footprint(Region::whole(30, 7), RectMode::None, Rect{}, RowSpans(7));
  WorkCounters c;
  const RleStream good = rle_encode(im, f, c);
  Image local(30, 7);

  RleStream too_long = good;
  too_long.runs.back().blank += 1;
  REQUIRE_THROWS_WITH(rle_decode_composite(too_long, f, local, Depth::ReceivedBehind, c),
                      Contains("past the footprint"));
  RleStream huge = good;
  huge.runs[0].nonblank = 0xFFFFFFFFu;
  REQUIRE_THROWS_WITH(rle_decode_composite(huge, f, local, Depth::ReceivedBehind, c),
                      Contains("past the footprint"));
  RleStream missing_pixels = good;
  missing_pixels.pixels.pop_back();
  REQUIRE_THROWS_WITH(rle_decode_composite(missing_pixels, f, local, Depth::ReceivedBehind, c),
                      Contains("non-blank pixels"));
  RleStream empty_run = good;
  empty_run.runs.insert(empty_run.runs.begin() + 1, RunHeader{0, 0});
  REQUIRE_THROWS_WITH(rle_decode_composite(empty_run, f, local, Depth::ReceivedBehind, c),
                      Contains("empty"));
  REQUIRE(local.count_nonblank() == 0);

  // byte-level corruption: a header announcing more pixels than the stream holds
  auto bytes = rle_serialize(good);
  bytes[4] = 0xFF;
  bytes[5] = 0xFF;
  REQUIRE_THROWS_WITH(rle_parse(bytes.data(), bytes.size()), Contains("RLE stream"));
  // a NaN smuggled into the pixel data of the first non-blank run
  bytes = rle_serialize(good);
  std::size_t offset = 0;
  for (const RunHeader& h : good.runs) {
    offset += kRunHeaderBytes;
    if (h.nonblank > 0) break;
  }
  REQUIRE(offset < bytes.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(bytes.data() + offset, &nan, sizeof nan);
  REQUIRE_THROWS_WITH(rle_parse(bytes.data(), bytes.size()), Contains("NaN"));
}

TEST_CASE("a message that does not fit the stage is rejected", "[bad-input]") {
  const auto scene = random_blob_scene(16, 16, 2, 3);
  const BinarySwapSchedule s(Splitting::Block, 16, 16, 2, VisibilityOrder::uniform(1, true));
  const Method& m = method_by_name("BS");
  ProcessorCompositor p0(m, s, 0, scene[0]), p1(m, s, 1, scene[1]);
  p0.prepare();
  p1.prepare();
  WorkCounters c;
  const Message wrong = p0.pack(1, c).at(0); // p0's outgoing half is p1's to keep, not p0's
  REQUIRE_THROWS_WITH(p0.absorb(1, {&wrong}, c), Contains("outside the kept region"));
  Message short_msg = p1.pack(1, c).at(0);
  REQUIRE_FALSE(short_msg.raw.empty());
  short_msg.raw.pop_back();
  REQUIRE_THROWS_WITH(p0.absorb(1, {&short_msg}, c), Contains("carries"));
  REQUIRE_THROWS_WITH(p0.absorb(1, {}, c), Contains("0 messages for 1 receives"));
}

TEST_CASE("a compositor built from a sparse subimage validates its stored pixels", "[bad-input]") {
  Image im(8, 8);
  im.at(5, 6) = {0.9f, 0, 0, 0.5f}; // not premultiplied
  const SparseSubimage sparse = SparseSubimage::from_image(im);
  const BinarySwapSchedule s(Splitting::Block, 8, 8, 2, VisibilityOrder::uniform(1, true));
  REQUIRE_THROWS_WITH(ProcessorCompositor(method_by_name("BS"), s, 1, sparse),
                      Contains("subimage 1: pixel (5, 6)") && Contains("not premultiplied"));
  im.at(5, 6) = {0.2f, 0, 0, 0.5f};
  REQUIRE_NOTHROW(ProcessorCompositor(method_by_name("BS"), s, 1, SparseSubimage::from_image(im)));
}
