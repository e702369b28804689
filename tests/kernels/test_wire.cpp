// The wire format (wire.hpp) against the in-process hand-over: every message of every method,
// encoded and decoded as the MPI backend does, must give the receiver the same footprint and
// pixels, so a schedule run through the wire ends with the very same image and work counters.
#include "compositing/inprocess.hpp"
#include "compositing/schedules/registry.hpp"
#include "compositing/synthetic.hpp"
#include "compositing/wire.hpp"
#include "tests/support/orders.hpp"

#include <catch2/catch.hpp>
#include <cstring>
#include <limits>

using namespace sortlast;

namespace {
bool same_segments(const Footprint& a, const Footprint& b) {
  if (a.segments.size() != b.segments.size() || a.pixels != b.pixels) return false;
  for (std::size_t i = 0; i < a.segments.size(); ++i) {
    const RowSegment &x = a.segments[i], &y = b.segments[i];
    if (x.y != y.y || x.x0 != y.x0 || x.x1 != y.x1) return false;
  }
  return a.bounds == b.bounds;
}

// run_schedule's loop, with every message sent as bytes: header, then payload
InProcessResult run_through_wire(const Method& method, const Schedule& schedule,
                                 std::vector<Image> subimages) {
  const int n = schedule.processors();
  std::vector<ProcessorCompositor> procs;
  for (int r = 0; r < n; ++r)
    procs.emplace_back(method, schedule, r, std::move(subimages[static_cast<std::size_t>(r)]));
  InProcessResult out;
  out.processors.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r)
    out.processors[static_cast<std::size_t>(r)].prepare =
        procs[static_cast<std::size_t>(r)].prepare();
  for (int k = 1; k <= schedule.rounds(); ++k) {
    // bytes[to][from] = (header, payload)
    std::vector<std::vector<std::pair<std::vector<std::uint8_t>, std::vector<std::uint8_t>>>> bytes(
        static_cast<std::size_t>(n),
        std::vector<std::pair<std::vector<std::uint8_t>, std::vector<std::uint8_t>>>(
            static_cast<std::size_t>(n)));
    std::vector<StageRecord> rec(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
      auto& p = procs[static_cast<std::size_t>(r)];
      const std::vector<Message> sent = p.pack(k, rec[static_cast<std::size_t>(r)].pack);
      const Round& rd = p.round(k);
      for (std::size_t m = 0; m < sent.size(); ++m) {
        std::vector<std::uint8_t> scratch;
        const PayloadView v = payload_bytes(sent[m], method, scratch);
        auto& slot = bytes[static_cast<std::size_t>(rd.sends[m].to)][static_cast<std::size_t>(r)];
        slot.first = encode_header(sent[m], rd.sends[m].region, method);
        REQUIRE(slot.first.size() == sent[m].header_bytes);
        slot.second.assign(v.bytes, v.bytes + v.size);
        REQUIRE(slot.second.size() == sent[m].payload_bytes);
      }
      record_sends(rec[static_cast<std::size_t>(r)], rd, sent);
    }
    for (int r = 0; r < n; ++r) {
      auto& p = procs[static_cast<std::size_t>(r)];
      const Round& rd = p.round(k);
      std::vector<Message> got;
      for (const Receive& rc : rd.receives) {
        const auto& [head, payload] =
            bytes[static_cast<std::size_t>(r)][static_cast<std::size_t>(rc.from)];
        Message m = decode_header(head.data(), head.size(), rc.region, method);
        decode_payload(payload.data(), payload.size(), method, m);
        got.push_back(std::move(m));
      }
      std::vector<const Message*> in;
      for (std::size_t i = 0; i < got.size(); ++i) {
        in.push_back(&got[i]);
        record_receive(rec[static_cast<std::size_t>(r)], rd.receives[i], got[i]);
      }
      p.absorb(k, in, rec[static_cast<std::size_t>(r)].absorb);
      out.processors[static_cast<std::size_t>(r)].stages.push_back(
          rec[static_cast<std::size_t>(r)]);
    }
  }
  out.final_image = gather(procs);
  return out;
}
} // namespace

TEST_CASE("every method's messages survive the wire: same image, counters and bytes", "[wire]") {
  std::vector<Method> methods(method_aliases().begin(), method_aliases().end());
  for (const char* name :
       {"radixk2x4-MBR-RLE", "radixk4x2-BR-raw", "23swap-MBR-LZ4", "23swap-BR-RLE",
        "directsend-none-raw", "directsend-MBR-zlib", "tree-MBR-RLE"})
    methods.push_back(method_by_name(name));
  for (const Method& method : methods) {
    for (const int n : {2, 8, 6}) {
      if (method.schedule.rfind("bswap", 0) == 0 && n == 6) continue;
      if (method.schedule.rfind("radixk", 0) == 0 && n != 8) continue;
      CAPTURE(method.name, n);
      const auto schedule = make_schedule(method.schedule, {61, 37, n, testing::mixed_order()});
      const std::vector<Image> images = random_blob_scene(61, 37, n, 7u + static_cast<unsigned>(n));
      const InProcessResult direct = run_schedule(method, *schedule, images);
      const InProcessResult wired = run_through_wire(method, *schedule, images);
      REQUIRE(wired.final_image.width() == direct.final_image.width());
      for (int y = 0; y < 37; ++y)
        for (int x = 0; x < 61; ++x)
          REQUIRE(wired.final_image.at(x, y) == direct.final_image.at(x, y));
      for (int r = 0; r < n; ++r) {
        const auto& a = direct.processors[static_cast<std::size_t>(r)];
        const auto& b = wired.processors[static_cast<std::size_t>(r)];
        REQUIRE(a.stages.size() == b.stages.size());
        for (std::size_t k = 0; k < a.stages.size(); ++k) {
          CHECK(a.stages[k].pack == b.stages[k].pack);
          CHECK(a.stages[k].absorb == b.stages[k].absorb);
          CHECK(a.stages[k].bytes_received() == b.stages[k].bytes_received());
        }
      }
    }
  }
}

TEST_CASE("a decoded header gives back the sender's footprint", "[wire]") {
  const Image img = random_sparse(40, 30, 0.2, 3);
  // interleaved region: every third row from row 1, columns [5, 33)
  const Region region{5, 33, 1, 3, 9};
  WorkCounters c;
  const RowSpans mbr = compute_mbr(img, region, c);
  const Rect br = compute_br(img, region, c);
  for (const RectMode mode : {RectMode::None, RectMode::Single, RectMode::Multiple}) {
    Method method = method_by_name("BSLMBR");
    method.rect = mode;
    Message m;
    m.footprint = make_footprint(region, mode, br, mbr);
    m.payload_bytes = m.footprint.pixels * kPixelBytes;
    m.header_bytes = kMessageFixedHeaderBytes + geometry_bytes(mode, m.footprint);
    const std::vector<std::uint8_t> h = encode_header(m, region, method);
    const Message back = decode_header(h.data(), h.size(), region, method);
    CHECK(same_segments(back.footprint, m.footprint));
    CHECK(back.payload_bytes == m.payload_bytes);
  }
}

TEST_CASE("corrupt headers are refused, naming what is wrong", "[wire]") {
  const Method method = method_by_name("BSLMBR");
  const Region region{0, 16, 0, 2, 8};
  Image img(16, 16);
  img.at(3, 2) = Pixel{0.5f, 0.5f, 0.5f, 0.5f};
  img.at(9, 6) = Pixel{0.5f, 0.5f, 0.5f, 0.5f};
  WorkCounters c;
  Message m;
  m.footprint = make_footprint(region, RectMode::Multiple, Rect{}, compute_mbr(img, region, c));
  m.payload_bytes = m.footprint.pixels * kPixelBytes;
  m.header_bytes = kMessageFixedHeaderBytes + geometry_bytes(RectMode::Multiple, m.footprint);
  const std::vector<std::uint8_t> good = encode_header(m, region, method);
  REQUIRE(good.size() == 16 + 8 + 3 * 8); // rows 1..3 (y = 2, 4, 6)
  auto with = [&](std::size_t at, std::int32_t v) {
    std::vector<std::uint8_t> b = good;
    std::memcpy(b.data() + at, &v, sizeof v);
    return b;
  };
  const auto refuse = [&](const std::vector<std::uint8_t>& b, const char* text) {
    CHECK_THROWS_WITH(decode_header(b.data(), b.size(), region, method), Catch::Contains(text));
  };
  refuse(std::vector<std::uint8_t>(good.begin(), good.end() - 1), "expected");
  refuse(with(16, -1), "outside the region");             // first row index
  refuse(with(20, 8), "outside the region");              // last row index past the region's rows
  refuse(with(28, 20), "outside the region");             // span past the region's columns
  refuse(with(8, 3), "pixels announced");                 // pixel count
  refuse(with(12, 2 | (2 << 16)), "codec");               // zlib, not RLE
  refuse(with(28, 0), "begin or end with an empty span"); // the first row's span emptied
}

// Found by fuzz_wire (tests/fuzz/corpus/wire/regress-br-x1-overflow): a BR whose x1 was
// 2^31 - 1 overflowed the row search (signed overflow, UB) before it was found not to fit.
TEST_CASE("a bounding rectangle outside the region is refused before any arithmetic on it",
          "[wire]") {
  const Method method = method_by_name("BSLBR");
  const Region region{2, 14, 1, 2, 6}; // rows 1, 3, ..., 11; columns [2, 14)
  Image img(16, 16);
  img.at(5, 3) = Pixel{0.5f, 0.5f, 0.5f, 0.5f};
  WorkCounters c;
  Message m;
  m.footprint = make_footprint(region, RectMode::Single, compute_br(img, region, c), RowSpans{});
  m.payload_bytes = m.footprint.pixels * kPixelBytes;
  m.header_bytes = kMessageFixedHeaderBytes + geometry_bytes(RectMode::Single, m.footprint);
  const std::vector<std::uint8_t> good = encode_header(m, region, method);
  REQUIRE(good.size() == 16 + 16);
  REQUIRE(decode_header(good.data(), good.size(), region, method).footprint.pixels == 1);
  const std::int32_t big = std::numeric_limits<std::int32_t>::max();
  // x0, y0, x1, y1 at bytes 16, 20, 24, 28: each pushed out of [2, 14) x [1, 12) in turn
  for (const auto& [at, v] : std::vector<std::pair<std::size_t, std::int32_t>>{
           {16, 1}, {20, 0}, {24, 15}, {28, 13}, {24, big}, {28, big}, {16, -big}, {20, -big}}) {
    std::vector<std::uint8_t> b = good;
    std::memcpy(b.data() + at, &v, sizeof v);
    INFO("byte " << at << " = " << v);
    CHECK_THROWS_WITH(decode_header(b.data(), b.size(), region, method),
                      Catch::Contains("not inside the region"));
  }
  // an empty rectangle other than the all-zero one encode_header writes (empty rectangles
  // compare equal, so it once passed as "no pixels" into the row search): [0, 0) x [0, 2^31 - 1)
  std::vector<std::uint8_t> empty = good;
  const std::int32_t hostile[4] = {0, 0, 0, big};
  std::memcpy(empty.data() + 16, hostile, sizeof hostile);
  const std::uint32_t no_pixels = 0;
  std::memcpy(empty.data() + 8, &no_pixels, sizeof no_pixels);
  const std::uint64_t no_bytes = 0;
  std::memcpy(empty.data(), &no_bytes, sizeof no_bytes);
  CHECK_THROWS_WITH(decode_header(empty.data(), empty.size(), region, method),
                    Catch::Contains("not inside the region"));
}
