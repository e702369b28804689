// Every compositing schedule through the one seam: trees, the generic round rule, final images
// against the serial reference within the stated bound, and message sizes on dense images
// against each schedule's closed form.
#include "compositing/inprocess.hpp"
#include "compositing/schedules/binary_swap.hpp"
#include "compositing/schedules/registry.hpp"
#include "scene/camera.hpp"
#include "scene/decomposition.hpp"
#include "tests/support/naive.hpp"
#include "tests/support/orders.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <unistd.h>

using namespace sortlast;
using Catch::Matchers::Contains;

namespace {
// Schedules that allow n, with k-vectors for radix-k.
std::vector<std::string> schedules_for(int n) {
  std::vector<std::string> v{"23swap", "directsend", "tree"};
  if (is_power_of_two(n)) {
    v.emplace_back("bswap-block");
    v.emplace_back("bswap-interleaved");
  }
  static const std::map<int, std::vector<std::string>> radix{
      {2, {"radixk2"}},
      {3, {"radixk3"}},
      {5, {"radixk5"}},
      {6, {"radixk2x3", "radixk3x2"}},
      {7, {"radixk7"}},
      {12, {"radixk3x4", "radixk4x3", "radixk2x2x3"}},
      {64, {"radixk8x8", "radixk4x4x4", "radixk2x32"}},
      {100, {"radixk10x10", "radixk4x25"}},
      {1024, {"radixk32x32", "radixk4x4x4x4x4"}}};
  if (auto it = radix.find(n); it != radix.end())
    v.insert(v.end(), it->second.begin(), it->second.end());
  return v;
}

OrderForTree mixed() {
  return sortlast::testing::mixed_order();
}

std::unique_ptr<Schedule> schedule(const std::string& name, int w, int h, int n,
                                   const OrderForTree& order = rank_order()) {
  return make_schedule(name, {w, h, n, order});
}

std::vector<Image> uniform_layers(int w, int h, int n, float alpha) {
  std::vector<Image> v;
  for (int i = 0; i < n; ++i) {
    Image im(w, h);
    for (Pixel& p : im.pixels())
      p = {alpha * 0.5f, alpha * 0.25f, alpha * 0.125f, alpha};
    v.push_back(std::move(im));
  }
  return v;
}
} // namespace

TEST_CASE("2-3 trees: groups of two and three, binary for powers of two, n = 1..1024",
          "[schedules][tree]") {
  for (int n = 1; n <= 1024; ++n) {
    const CompositingTree t = CompositingTree::two_three(n);
    REQUIRE(t.leaves() == n);
    REQUIRE(t.starts(t.depth()) == std::vector<int>{0, n});
    for (int l = 1; l <= t.depth(); ++l)
      for (int c : t.child_counts(l))
        REQUIRE((c == 2 || c == 3));
    REQUIRE(t.is_binary() == is_power_of_two(n));
    if (is_power_of_two(n)) REQUIRE(t.shape() == CompositingTree::binary(n).shape());
    // every rank's node at every level holds it
    for (int r = 0; r < n; r += 7)
      for (int l = 0; l <= t.depth(); ++l)
        REQUIRE((t.node_first(r, l) <= r && r < t.node_last(r, l)));
  }
  REQUIRE(CompositingTree::two_three(5).shape() == "2,3|2");
  REQUIRE(CompositingTree::uniform({3, 4}).shape() == "3,3,3,3|4");
  REQUIRE_THROWS_WITH(CompositingTree(4, {{2, 1}, {2}}), Contains("level 1 groups 3 of the 4"));
}

TEST_CASE("decompositions of any tree tile the volume in slabs ordered by the view",
          "[schedules][decomposition]") {
  const Box3 volume{{0, 0, 0}, {61, 40, 97}};
  std::vector<CompositingTree> trees{CompositingTree::uniform({3, 4}),
                                     CompositingTree::uniform({10, 10})};
  for (int n : {2, 3, 5, 6, 7, 12, 100, 64})
    trees.push_back(CompositingTree::two_three(n));
  SplitMix64 rng(5);
  for (const CompositingTree& t : trees) {
    const KdDecomposition kd(volume, t);
    long long total = 0;
    for (int r = 0; r < t.leaves(); ++r)
      total += kd.leaf(r).voxels();
    REQUIRE(total == volume.voxels());
    for (int l = 1; l <= t.depth(); ++l) {
      const auto a = static_cast<std::size_t>(t.axis(l));
      for (int r = 0; r < t.leaves(); ++r) {
        // my level-(l-1) box is a slab of my level-l box along its axis, next to the following
        // sibling's
        const Box3 parent = kd.subtree(r, l), mine = kd.subtree(r, l - 1);
        for (std::size_t o = 0; o < 3; ++o)
          if (o != a) REQUIRE((mine.lo[o] == parent.lo[o] && mine.hi[o] == parent.hi[o]));
        const int next = t.node_last(r, l - 1);
        if (next < t.node_last(r, l)) REQUIRE(kd.subtree(next, l - 1).lo[a] == mine.hi[a]);
      }
    }
    // front to back: a rank's centre never lies farther along d than a later sibling's at the
    // level that separates them
    for (int trial = 0; trial < 20; ++trial) {
      const Vec3 d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      const auto ftb = kd.visibility(d).front_to_back(t);
      REQUIRE(static_cast<int>(ftb.size()) == t.leaves());
      for (std::size_t i = 0; i + 1 < ftb.size(); ++i) {
        const int a = ftb[i], b = ftb[i + 1];
        int l = 1;
        while (t.node_index(a, l) != t.node_index(b, l))
          ++l;
        const Box3 ba = kd.subtree(a, l - 1), bb = kd.subtree(b, l - 1);
        const auto ax = static_cast<std::size_t>(t.axis(l));
        const double ca = 0.5 * (ba.lo[ax] + ba.hi[ax]), cb = 0.5 * (bb.lo[ax] + bb.hi[ax]);
        if (d[ax] != 0.0f) REQUIRE((ca - cb) * d[ax] < 0);
      }
    }
  }
}

TEST_CASE("the generic round rule gives binary swap's own rounds", "[schedules]") {
  for (Splitting sp : {Splitting::Block, Splitting::Interleaved})
    for (int n : {2, 8, 32}) {
      // (a screen where no region is empty: binary swap sends a header even for an empty one)
      const BinarySwapSchedule s(sp, 67, 64, n, mixed()(CompositingTree::binary(n)));
      for (int r = 0; r < n; ++r)
        for (int k = 1; k <= s.rounds(); ++k) {
          const Round fast = s.round(r, k), generic = s.Schedule::round(r, k);
          REQUIRE(fast.kept == generic.kept);
          REQUIRE(generic.sends.size() == 1);
          REQUIRE(generic.receives.size() == 1);
          REQUIRE(fast.sends[0].to == generic.sends[0].to);
          REQUIRE(fast.sends[0].region == generic.sends[0].region);
          REQUIRE(fast.receives[0].from == generic.receives[0].from);
          REQUIRE(fast.receives[0].region == generic.receives[0].region);
          REQUIRE(fast.receives[0].depth == generic.receives[0].depth);
          REQUIRE_FALSE(generic.receives[0].replaces);
        }
    }
}

TEST_CASE("radix-k with k = 2 everywhere is binary swap with block splitting", "[schedules]") {
  for (int n : {2, 4, 16, 64}) {
    const auto scene = random_blob_scene(45, 38, n, 77 + static_cast<std::uint64_t>(n));
    std::string ks = "radixk2";
    for (int m = n / 2; m > 1; m /= 2)
      ks += "x2";
    for (const char* rc : {"BR-raw", "MBR-RLE", "none-RLE"}) {
      const InProcessResult a =
          run_in_process(method_by_name(fmt::format("bswap-block-{}", rc)), scene, mixed());
      const InProcessResult b =
          run_in_process(method_by_name(fmt::format("{}-{}", ks, rc)), scene, mixed());
      REQUIRE(a.final_image.pixels() == b.final_image.pixels());
      for (int r = 0; r < n; ++r)
        for (std::size_t k = 0; k < a.processors[0].stages.size(); ++k) {
          const StageRecord &x = a.processors[static_cast<std::size_t>(r)].stages[k],
                            &y = b.processors[static_cast<std::size_t>(r)].stages[k];
          REQUIRE(x.pack == y.pack);
          REQUIRE(x.absorb == y.absorb);
          REQUIRE(x.bytes_sent() == y.bytes_sent());
          REQUIRE(x.sends[0].to == y.sends[0].to);
        }
    }
  }
}

TEST_CASE("every schedule's final image is the serial reference within its bound, n = 1 to 1024",
          "[schedules][numerics]") {
  for (int n : {1, 2, 3, 5, 6, 7, 12, 64, 100, 1024}) {
    const int w = n <= 100 ? 47 : 64, h = n <= 100 ? 41 : 48;
    const auto scene = random_blob_scene(w, h, n, 500 + static_cast<std::uint64_t>(n));
    for (const std::string& name : schedules_for(n)) {
      const auto s = schedule(name, w, h, n, mixed());
      const ImageLD exact = composite_reference_long_double(scene, s->front_to_back());
      const ErrorBound bound = over_depth_bound(s->over_depth(), n);
      const std::vector<std::string> modes =
          n <= 100 ? std::vector<std::string>{"none-raw", "BR-raw",  "MBR-raw",  "none-RLE",
                                              "BR-RLE",   "MBR-RLE", "none-LZ4", "MBR-zlib"}
                   : std::vector<std::string>{"none-raw", "MBR-RLE"};
      for (const std::string& mode : modes) {
        INFO(fmt::format("{}-{} n = {}", name, mode, n));
        const InProcessResult r = run_schedule(method_by_name(name + "-" + mode), *s, scene);
        REQUIRE(error_to_bound_ratio(r.final_image, exact, bound) <= 1.0);
        // the final regions tile the screen (gather checks it) and the trace has every round
        for (const ProcessorTrace& p : r.processors)
          REQUIRE(p.stages.size() == static_cast<std::size_t>(s->rounds()));
      }
    }
  }
}

TEST_CASE("bytes on dense images follow each schedule's closed form", "[schedules]") {
  // rect none, codec raw, every pixel non-blank: the pixels a processor sends are what it gave
  // away: the screen minus its final region (binary swap, radix-k, direct send: every round
  // it sends its old region but the piece it keeps); tree reduction sends the whole screen once
  // from every processor but 0. Headers are 16 bytes a message.
  for (int n : {2, 3, 5, 6, 7, 12, 64, 100}) {
    const int w = 40, h = 36;
    const std::int64_t area = std::int64_t(w) * h;
    const auto scene = uniform_layers(w, h, n, 0.25f);
    for (const std::string& name : schedules_for(n)) {
      INFO(fmt::format("{} n = {}", name, n));
      const auto s = schedule(name, w, h, n);
      const InProcessResult r = run_schedule(method_by_name(name + "-none-raw"), *s, scene);
      std::int64_t total = 0;
      for (int rank = 0; rank < n; ++rank) {
        std::uint64_t pixels = 0, header = 0, payload = 0, messages = 0;
        for (const StageRecord& st : r.processors[static_cast<std::size_t>(rank)].stages) {
          pixels += st.pixels_sent();
          header += st.header_bytes_sent();
          payload += st.payload_bytes_sent();
          messages += st.sends.size();
        }
        REQUIRE(payload == pixels * kPixelBytes);
        REQUIRE(header == messages * kMessageFixedHeaderBytes);
        total += static_cast<std::int64_t>(pixels);
        const std::int64_t kept = s->final_region(rank).area();
        if (name == "tree")
          REQUIRE(pixels == static_cast<std::uint64_t>(rank == 0 ? 0 : area));
        else if (name != "23swap" || is_power_of_two(n))
          REQUIRE(pixels == static_cast<std::uint64_t>(area - kept));
        else
          SUCCEED("2-3 swap: checked on the totals below");
      }
      if (name == "23swap") {
        // each round, every group receives (children - 1) screens from its other children,
        // plus what a member's new band takes from its own child where bands do not nest
        std::int64_t floor = 0;
        for (int l = 1; l <= s->tree().depth(); ++l)
          for (int c : s->tree().child_counts(l))
            floor += (c - 1) * area;
        REQUIRE(total >= floor);
        if (is_power_of_two(n))
          REQUIRE(total == floor);
        else
          REQUIRE(total <= floor + floor / 2);
      }
    }
  }
}

TEST_CASE("schedules are chosen by name in one registry", "[schedules][bad-input]") {
  REQUIRE(schedule_list().size() == 5);
  REQUIRE_THROWS_WITH(schedule("bswap-block", 8, 8, 12), Contains("got n = 12"));
  REQUIRE_THROWS_WITH(schedule("radixk8x8", 8, 8, 32), Contains("product is 64, n = 32"));
  REQUIRE_THROWS_WITH(schedule("radixk8x", 8, 8, 8), Contains("ends in 'x'"));
  REQUIRE_THROWS_WITH(schedule("radixk", 8, 8, 8), Contains("expected radixk<k1>x<k2>"));
  REQUIRE_THROWS_WITH(schedule("binaryswap", 8, 8, 8),
                      Contains("unknown schedule 'binaryswap'") && Contains("radixk<k1>x<k2>"));
  REQUIRE(method_by_name("BSLMBRC").canonical() == "bswap-interleaved-MBR-RLE");
  REQUIRE(method_by_name("BS").canonical() == "bswap-block-BR-raw");
  REQUIRE(method_by_name("radixk4x4x4-none-RLE").name == "radixk4x4x4-none-RLE");
  for (const Method& m : all_methods())
    REQUIRE(method_by_name(m.canonical()).canonical() == m.canonical());
}

TEST_CASE("an image gives back the pages outside the region it keeps, and keeps the region",
          "[schedules][memory]") {
  const Pixel full{0.25f, 0.25f, 0.25f, 0.5f};
  Image im(1024, 1024); // 16 MiB: a mapping of its own
  for (Pixel& p : im.pixels())
    p = full;
  for (const Region keep : {Region{100, 600, 200, 1, 300}, Region{0, 1024, 7, 8, 100}}) {
    Image copy = im;
    const std::size_t given = copy.discard_outside(keep);
    REQUIRE(given > 0);
    bool kept = true, blank_far_away = true;
    for (int y = 0; y < 1024; ++y)
      for (int x = 0; x < 1024; ++x) {
        if (keep.contains(x, y)) kept = kept && copy.at(x, y) == full;
        // a page holds 256 pixels: pixels farther than a row from the region were given back
        else if (keep.y_step == 1 && (y < keep.y_first - 1 || y > keep.row_y(keep.rows - 1) + 1))
          blank_far_away = blank_far_away && is_blank(copy.at(x, y));
      }
    REQUIRE(kept);
    REQUIRE(blank_far_away);
  }
  Image small(16, 16); // from calloc: nothing is given back, nothing changes
  for (Pixel& p : small.pixels())
    p = full;
  REQUIRE(small.discard_outside(Region{0, 4, 0, 1, 4}) == 0);
  REQUIRE(small.at(15, 15) == full);
}

TEST_CASE("told which rows were written an image gives back the same written pages and skips the "
          "rest",
          "[schedules][memory]") {
  if (sysconf(_SC_PAGESIZE) != 4096) {
    WARN("the expected byte counts assume 4 KiB pages: skipped"); // (x86-64 has them)
    return;
  }
  const Pixel full{0.25f, 0.25f, 0.25f, 0.5f};
  // rows 300..499 written (a subimage's BR), columns 0..1023: 64 rows of it fill 1 MiB
  Image im(1024, 1024);
  for (int y = 300; y < 500; ++y)
    std::fill(im.row(y), im.row(y) + 1024, full);
  std::vector<std::uint8_t> written(1024, 0);
  for (int y = 300; y < 500; ++y)
    written[static_cast<std::size_t>(y)] = 1;
  const Region keep{0, 1024, 7, 8, 100}; // every 8th row from 7: gaps of 7 rows (112 KiB)
  Image plain = im, told = im;
  const std::size_t given_plain = plain.discard_outside(keep);
  const std::size_t given_told = told.discard_outside(keep, written);
  // the plain form also "gives back" pages of rows never written (they held no memory)
  REQUIRE(given_told > 0);
  REQUIRE(given_told < given_plain);
  // Rows are 16 KiB, four whole pages. Given back: the 24 gaps of 7 rows between kept rows 303
  // and 495, and rows 496..499 (64 KiB, the minimum); not rows 300..302, 48 KiB of written
  // stretch in the gap 296..302, under the 64 KiB a system call must give back.
  REQUIRE(given_told == (24 * 7 + 4) * 1024 * 16);
  bool same_kept = true;
  for (int y = 0; y < 1024; ++y)
    for (int x = 0; x < 1024; ++x)
      if (keep.contains(x, y)) same_kept = same_kept && told.at(x, y) == plain.at(x, y);
  REQUIRE(same_kept);
  for (int y = 0; y < 1024; ++y) {
    const bool still = (y >= 300 && y < 303) || (keep.contains_row(y) && y >= 300 && y < 500);
    REQUIRE(written[static_cast<std::size_t>(y)] == still);
    if (!still) REQUIRE(is_blank(told.at(512, y)));
  }
  // again with nothing written since: no page to give back, no call made
  REQUIRE(told.discard_outside(keep, written) == 0);
  std::vector<std::uint8_t> wrong(10, 1);
  REQUIRE_THROWS_WITH(told.discard_outside(keep, wrong), Contains("10 row flags for 1024 rows"));
}
