// Stiff and extreme cases, measured against the exact (long double) result and the error bounds
// derived for the code as written (kernels/compositing/reference.hpp, docs/numerics.md): many
// layers of low alpha, alpha near 1, tiny alpha and denormals, a layer sequence that makes every
// rounding of the linear path go the same way, odd and huge screens, degenerate images.
#include "compositing/inprocess.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <sys/resource.h>

using namespace sortlast;

namespace {
struct Ratios {
  double tree = 0;   // binary swap (every method given) against the tree bound
  double linear = 0; // the serial float reference against the linear bound
};

// Runs `methods` on the scene and checks the final image and the serial float reference against
// the exact result within their bounds; returns the largest error / bound ratios seen.
Ratios check_against_exact(const std::vector<Image>& scene,
                           const std::vector<const Method*>& methods,
                           const VisibilityOrder& order) {
  const int n = static_cast<int>(scene.size());
  const auto ftb = order.front_to_back(n);
  const ImageLD exact = composite_reference_long_double(scene, ftb);
  Ratios r;
  r.linear =
      error_to_bound_ratio(composite_reference(scene, ftb), exact, linear_composite_bound(n));
  INFO(fmt::format("n={} {}x{}: linear error / bound {:.3e}", n, scene[0].width(),
                   scene[0].height(), r.linear));
  REQUIRE(r.linear <= 1.0);
  for (const Method* m : methods) {
    const InProcessResult res = run_in_process(*m, scene, order);
    const double ratio = error_to_bound_ratio(res.final_image, exact, tree_composite_bound(n));
    INFO(fmt::format("{}: tree error / bound {:.3e}", m->name, ratio));
    REQUIRE(ratio <= 1.0);
    for (const Pixel& p : res.final_image.pixels())
      REQUIRE(pixel_problem(p) == nullptr);
    r.tree = std::max(r.tree, ratio);
  }
  return r;
}

// One of the study's methods, by name (a pointer into all_methods()).
const Method* study(std::string_view name) {
  for (const Method& m : all_methods())
    if (m.name == name) return &m;
  throw std::invalid_argument(std::string(name));
}

std::vector<const Method*> every_method() {
  std::vector<const Method*> v;
  for (const Method& m : all_methods())
    v.push_back(&m);
  return v;
}

// n layers of w x h pixels; alpha(layer, pixel) chooses each opacity, colour random in [0, a].
std::vector<Image> layers(int w, int h, int n, std::uint64_t seed,
                          const std::function<float(int, SplitMix64&)>& alpha) {
  std::vector<Image> scene;
  SplitMix64 rng(seed);
  for (int i = 0; i < n; ++i) {
    Image im(w, h);
    for (Pixel& p : im.pixels())
      p = random_pixel(rng, alpha(i, rng));
    scene.push_back(std::move(im));
  }
  return scene;
}

// Front-to-back order 0, 1, ..., n-1 for the linear path and the layers' own order for the tree:
// with every level's low side in front, rank order is depth order.
VisibilityOrder in_rank_order(int n) {
  return VisibilityOrder::uniform(binary_swap_stages(n), true);
}

struct StiffCase {
  std::string name;
  std::vector<Image> scene;
};

// The cases where the bounds should be tight, and two where they are loose (and why).
std::vector<StiffCase> stiff_cases() {
  std::vector<StiffCase> cases;
  for (int n : {64, 1024, 4096}) {
    const float a = 1.0f / static_cast<float>(n);
    cases.push_back({fmt::format("alpha = 1/n, n = {}", n),
                     layers(8, 8, n, 1, [a](int, SplitMix64&) { return a; })});
    const float c = 6.0f / static_cast<float>(n);
    cases.push_back({fmt::format("alpha = 6/n (A -> 1 - e^-6), n = {}", n),
                     layers(8, 8, n, 2, [c](int, SplitMix64&) { return c; })});
  }
  // A front layer at the ray caster's early-termination opacity 1 - 2^-20, then faint layers:
  // t = 1 - A cancels, so t carries A's absolute error at 2^4 relative
  cases.push_back({"front alpha 1 - 2^-20, then 4095 layers of 1/4096",
                   layers(8, 8, 4096, 3, [](int i, SplitMix64&) {
                     return i == 0 ? 1.0f - std::ldexp(1.0f, -20) : 1.0f / 4096;
                   })});
  // Opacity reaching 1 - 2^-20 over many layers (each segment of a ray stops there)
  cases.push_back(
      {"random alpha in [0.9, 0.99], 1024 layers",
       layers(8, 8, 1024, 4, [](int, SplitMix64& rng) { return rng.uniform(0.9f, 0.99f); })});
  // The linear path's worst case: behind a front of alpha 3/4 (t = 1/4), each layer adds a
  // little over half an ulp of A, so every rounding of A + t a goes up by the same amount
  const float half_ulp_plus = 1.004f * std::ldexp(1.0f, -25) / 0.25f;
  cases.push_back({"alpha 3/4, then 4095 layers each adding just over half an ulp of A",
                   layers(8, 8, 4096, 5, [half_ulp_plus](int i, SplitMix64&) {
                     return i == 0 ? 0.75f : half_ulp_plus;
                   })});
  // Tiny opacities: every bound is relative to A, so these are judged at A's own scale
  cases.push_back(
      {"alpha in [1e-30, 2e-30], 1024 layers",
       layers(8, 8, 1024, 6, [](int, SplitMix64& rng) { return rng.uniform(1e-30f, 2e-30f); })});
  // Denormal opacities (1e-42 is below float's smallest normal 1.2e-38): the absolute term
  cases.push_back(
      {"alpha 1e-42 (denormal) and 1e-30 alternating, 1024 layers",
       layers(8, 8, 1024, 7, [](int i, SplitMix64&) { return (i % 2) ? 1e-30f : 1e-42f; })});
  // Loose on purpose: layers beyond ~20 contribute nothing once A is near 1
  cases.push_back(
      {"random alpha in [0.01, 0.99], 1024 layers (loose: A saturates)",
       layers(8, 8, 1024, 8, [](int, SplitMix64& rng) { return rng.uniform(0.01f, 0.99f); })});
  return cases;
}
} // namespace

TEST_CASE("stiff cases stay within the derived bounds, and each bound is reached to 1 %",
          "[numerics]") {
  const std::vector<const Method*> methods = {study("BS"), study("BSLMBRC"), study("BSLC")};
  std::string table =
      "| case | linear error / bound | binary swap error / bound |\n|---|---|---|\n";
  Ratios tightest;
  for (const StiffCase& c : stiff_cases()) {
    INFO(c.name);
    const Ratios r =
        check_against_exact(c.scene, methods, in_rank_order(static_cast<int>(c.scene.size())));
    table += fmt::format("| {} | {:.2e} | {:.2e} |\n", c.name, r.linear, r.tree);
    tightest.linear = std::max(tightest.linear, r.linear);
    tightest.tree = std::max(tightest.tree, r.tree);
  }
  std::ofstream(SORTLAST_TEST_OUT "/numerics_ratios.md") << table;
  INFO(table);
  // each bound is reached to 1 % by some case: a bound much looser than the code's error fails
  REQUIRE(tightest.linear >= 0.01);
  REQUIRE(tightest.tree >= 0.01);
}

TEST_CASE("the half-ulp sequence makes the linear path's error grow with n", "[numerics]") {
  // Guards the bound's shape: the error of that sequence is a fixed fraction of (n + 2) u A
  const float a = 1.004f * std::ldexp(1.0f, -25) / 0.25f;
  double previous = 0;
  for (int n : {256, 1024, 4096}) {
    const auto scene = layers(4, 4, n, 5, [a](int i, SplitMix64&) { return i == 0 ? 0.75f : a; });
    const auto ftb = in_rank_order(n).front_to_back(n);
    const Image got = composite_reference(scene, ftb);
    const ImageD want = composite_reference_double(scene, ftb);
    const double err = max_abs_difference(got, want);
    INFO("n " << n << ": error " << err);
    REQUIRE(err > 0.3 * (n - 1) * std::ldexp(1.0, -25)); // ~half an ulp of 0.75 per layer
    REQUIRE(err > 3 * previous);
    previous = err;
  }
}

TEST_CASE("tiny and denormal opacities: the exact result to a relative tolerance", "[numerics]") {
  // Expected values in long double; an all-zero output must fail, so check relative error
  const auto scene = layers(4, 4, 1024, 11, [](int i, SplitMix64& rng) {
    return (i % 2) ? rng.uniform(1e-30f, 2e-30f) : 1e-42f;
  });
  const auto ftb = in_rank_order(1024).front_to_back(1024);
  const ImageLD exact = composite_reference_long_double(scene, ftb);
  for (const char* name : {"BS", "BSLMBRC"}) {
    const InProcessResult r = run_in_process(method_by_name(name), scene, in_rank_order(1024));
    for (std::size_t p = 0; p < r.final_image.area(); ++p) {
      const Pixel& got = r.final_image.pixels()[p];
      const auto& want = exact.pixels[p];
      REQUIRE(want[3] > 5e-28L); // 512 layers of >= 1e-30 each
      REQUIRE(std::fabs(got.a - want[3]) <= 1e-5L * want[3]);
      REQUIRE(std::fabs(got.r - want[0]) <= 1e-5L * want[3]);
    }
  }
}

TEST_CASE("screens 1x1, 1xN, Nx1 and 509x503 work for every method", "[numerics]") {
  const std::pair<int, int> sizes[] = {{1, 1}, {1, 77}, {77, 1}, {509, 503}};
  for (const auto& [w, h] : sizes) {
    const auto scene = random_blob_scene(w, h, 8, static_cast<std::uint64_t>(w * 1000 + h));
    check_against_exact(scene, every_method(), VisibilityOrder::uniform(3, true));
  }
}

TEST_CASE("a 4096x4096 screen composites correctly at n = 2", "[numerics][large]") {
  const auto scene = random_blob_scene(4096, 4096, 2, 4096);
  check_against_exact(scene, {study("BS"), study("BSLMBRC")}, VisibilityOrder::uniform(1, false));
}

namespace {
// Peak resident memory of this process so far (getrusage: the kernel's high-water mark).
double peak_rss_gib() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / (1024.0 * 1024.0); // ru_maxrss is in KiB
}

// Each of the three cases below must stay within this peak (tests/CMakeLists.txt runs them one
// at a time beside light tests, so two at once stay far inside 24 GiB). What the memory is:
// the 64 subimages kept sparse (2.6 GB of blob pixels), the 64 processors' screens where they
// composite (about the same again), one pair of messages at a time, the exact double screen
// (512 MiB) and the final image (256 MiB); measured 5.9-6.3 GiB on a 2-core VM (2026-12-18).
// Before: 18.6 GB, because every test screen and message was dense; on kernels that make a
// read of a never-written page resident (this VM class), reading 64 blank screens is 16 GiB.
constexpr double kHeavyBudgetGiB = 8.0;

// 64 screens of 256 MiB, kept sparse: the scene is made one screen at a time
// (random_blob_sparse_scene).
void check_4096_at_64(std::initializer_list<const char*> methods) {
  const int n = 64;
  const VisibilityOrder order = VisibilityOrder::uniform(6, true);
  const auto ftb = order.front_to_back(n);
  // made once (37 s of the VM's CPU) and copied for each method but the last, which takes it
  std::vector<SparseSubimage> scene = random_blob_sparse_scene(4096, 4096, n, 64);
  const ImageD exact = composite_reference_double(scene, ftb);
  const double bound = tree_composite_bound(n).max_abs();
  std::size_t left = methods.size();
  for (const char* name : methods) {
    const InProcessResult r =
        run_in_process(method_by_name(name), --left == 0 ? std::move(scene) : scene, order);
    const double err = max_abs_difference(r.final_image, exact);
    INFO(name << ": error " << err << ", bound " << bound);
    REQUIRE(err <= bound);
    REQUIRE(r.final_image.count_nonblank() > 4096u * 4096u / 4);
  }
  INFO("peak RSS " << peak_rss_gib() << " GiB, budget " << kHeavyBudgetGiB << " GiB");
  CHECK(peak_rss_gib() <= kHeavyBudgetGiB);
}
} // namespace

TEST_CASE("in-process runs from sparse and from dense subimages do the same work", "[numerics]") {
  // The sparse path (what the heavy cases below use) reads only rows that were written; its
  // images, messages and counters must be those of the dense path, which reads every pixel.
  const int w = 301, h = 173, n = 8;
  const VisibilityOrder order = VisibilityOrder::uniform(3, true);
  std::vector<Method> methods;
  for (const Method* m : every_method())
    methods.push_back(*m);
  for (const char* name :
       {"BSLBR-zlib", "BSLMBR-LZ4", "directsend-none-RLE", "radixk4x2-BR-raw", "tree-MBR-RLE"})
    methods.push_back(method_by_name(name));
  for (const Method& m : methods) {
    const InProcessResult dense = run_in_process(m, random_blob_scene(w, h, n, 7), order);
    const InProcessResult sparse = run_in_process(m, random_blob_sparse_scene(w, h, n, 7), order);
    INFO(m.name);
    REQUIRE(dense.final_image.count_nonblank() > 0);
    REQUIRE(max_abs_difference(dense.final_image, sparse.final_image) == 0.0);
    REQUIRE(dense.processors.size() == sparse.processors.size());
    for (std::size_t p = 0; p < dense.processors.size(); ++p) {
      const ProcessorTrace &a = dense.processors[p], &b = sparse.processors[p];
      CHECK(a.prepare == b.prepare);
      REQUIRE(a.stages.size() == b.stages.size());
      for (std::size_t k = 0; k < a.stages.size(); ++k) {
        CHECK(a.stages[k].pack == b.stages[k].pack);
        CHECK(a.stages[k].absorb == b.stages[k].absorb);
        CHECK(a.stages[k].bytes_sent() == b.stages[k].bytes_sent());
        CHECK(a.stages[k].bytes_received() == b.stages[k].bytes_received());
      }
    }
  }
}

// (the four cases together run every method of all_methods(): checked by the first). Each
// makes the scene once; the last method takes it, the others a copy, so the method holding most
// (BS, 6.5 GB, or BSBRC) runs last or alone.
TEST_CASE("a 4096x4096 screen at n = 64: BS", "[numerics][heavy]") {
  std::vector<std::string> covered = {"BS",     "BSBRC",  "BSLC",   "BSLBR",
                                      "BSLBRC", "BSLMBR", "BSLMBRC"};
  std::vector<std::string> all;
  for (const Method& m : all_methods())
    all.push_back(m.name);
  REQUIRE(all == covered);
  check_4096_at_64({"BS"});
}
TEST_CASE("a 4096x4096 screen at n = 64: BSLC and BSBRC", "[numerics][heavy]") {
  check_4096_at_64({"BSLC", "BSBRC"});
}
TEST_CASE("a 4096x4096 screen at n = 64: BSLBR and BSLBRC", "[numerics][heavy]") {
  check_4096_at_64({"BSLBR", "BSLBRC"});
}
TEST_CASE("a 4096x4096 screen at n = 64: BSLMBR and BSLMBRC", "[numerics][heavy]") {
  check_4096_at_64({"BSLMBR", "BSLMBRC"});
}

TEST_CASE("all-blank, all-dense, single-pixel and alternating images", "[numerics]") {
  const int w = 33, h = 17, n = 8;
  auto make = [&](auto&& fill) {
    std::vector<Image> scene;
    SplitMix64 rng(fill(-1, -1) ? 1 : 2);
    for (int i = 0; i < n; ++i) {
      Image im(w, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          if (fill(x + i, y)) im.at(x, y) = random_pixel(rng, rng.uniform(0.01f, 1.0f));
      scene.push_back(std::move(im));
    }
    return scene;
  };
  const std::vector<std::vector<Image>> scenes = {
      make([](int, int) { return false; }),                 // all blank
      make([](int, int) { return true; }),                  // all dense
      make([](int x, int y) { return x == 20 && y == 9; }), // one pixel (per layer)
      make([](int x, int y) { return (x + y) % 2 == 0; }),  // checkerboard, shifted per layer
  };
  for (const auto& scene : scenes)
    check_against_exact(scene, every_method(), VisibilityOrder::uniform(3, true));
}

TEST_CASE("n = 1 and n = 2 in process: the subimage itself, and exactly one over", "[numerics]") {
  const auto one = random_blob_scene(40, 30, 1, 3);
  const auto two = random_blob_scene(40, 30, 2, 4);
  for (const Method& m : all_methods()) {
    INFO(m.name);
    REQUIRE(run_in_process(m, one, VisibilityOrder::uniform(0, true)).final_image.pixels() ==
            one[0].pixels());
    for (bool low_in_front : {true, false}) {
      const VisibilityOrder order = VisibilityOrder::uniform(1, low_in_front);
      Image want(40, 30);
      const int f = low_in_front ? 0 : 1;
      over_span(two[static_cast<std::size_t>(f)].pixels().data(),
                two[static_cast<std::size_t>(1 - f)].pixels().data(), want.pixels().data(),
                want.area());
      REQUIRE(run_in_process(m, two, order).final_image.pixels() == want.pixels()); // bitwise
    }
  }
}
