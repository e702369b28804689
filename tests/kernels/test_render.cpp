// Scenes: phantoms, decomposition, camera and segmented ray casting.
#include "scene/decomposition.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "scene/raycast.hpp"
#include "tests/support/naive.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>

using namespace sortlast;

namespace {
std::array<int, 3> reduced(const std::string& name, int divisor) {
  auto d = phantom_default_dims(name);
  for (int& v : d)
    v = std::max(8, v / divisor);
  return d;
}

// Composite the segments in the decomposition's visibility order (serial reference).
Image composite_segments(const std::vector<SparseSubimage>& segs, const KdDecomposition& kd,
                         const Camera& cam) {
  std::vector<Image> dense;
  for (const auto& s : segs)
    dense.push_back(s.to_dense());
  return composite_reference(dense, kd.visibility(cam.direction).front_to_back(kd.processors()));
}
} // namespace

TEST_CASE("composite of segments equals the whole-volume render", "[render]") {
  for (const std::string name : {"belly", "skull", "cube", "torus"}) {
    const Volume vol = make_phantom(name, reduced(name, 8));
    const SegmentedRayCaster caster(vol, default_transfer_function(name), RenderSettings{});
    const ViewSweep sweep{5, 20.0f, 0.0f};
    for (int view : {0, 1, 3}) {
      const Camera cam = orbit_camera(vol.bounds(), sweep, view, 72, 64, 0.0f);
      const Image whole = caster.render_whole(cam).to_dense();
      REQUIRE(whole.count_nonblank() > 100); // the scene is on screen
      for (int n : {1, 2, 8, 64}) {
        const KdDecomposition kd(vol.bounds(), n);
        const auto segs = caster.render(cam, kd);
        const double err = max_abs_difference(composite_segments(segs, kd, cam), whole);
        INFO(fmt::format("{} view {} n {}: max abs error {:.3e}", name, view, n, err));
        REQUIRE(err <= 1e-4);
      }
    }
  }
}

TEST_CASE("empty-space skipping and brick shrinking change no pixel", "[render]") {
  for (const std::string name : {"belly", "skull", "slab"}) {
    const Volume vol = make_phantom(name, reduced(name, 8));
    RenderSettings all_samples;
    all_samples.skip_empty = false;
    all_samples.brick = 4;          // fine bricks, so that a reduced-size phantom has empty ones
    all_samples.termination = 1.0f; // no early termination either, on both sides
    RenderSettings skipping = all_samples;
    skipping.skip_empty = true;
    const TransferFunction tf = default_transfer_function(name);
    const SegmentedRayCaster slow(vol, tf, all_samples), fast(vol, tf, skipping);
    const Camera cam = orbit_camera(vol.bounds(), ViewSweep{7, 25.0f, 5.0f}, 2, 80, 70, 0.0f);
    RenderStats slow_stats, fast_stats;
    const KdDecomposition kd(vol.bounds(), 8);
    const auto a = slow.render(cam, kd, &slow_stats);
    const auto b = fast.render(cam, kd, &fast_stats);
    for (std::size_t r = 0; r < a.size(); ++r)
      REQUIRE(a[r].to_dense().pixels() == b[r].to_dense().pixels());
    INFO(fmt::format("{}: {} samples without skipping, {} with", name, slow_stats.samples,
                     fast_stats.samples));
    REQUIRE(fast_stats.samples < slow_stats.samples); // and it does leave work out
  }
}

TEST_CASE("a termination opacity above 1 never stops a segment and 0 or NaN are refused",
          "[render]") {
  // (what bench/render_bench's no-termination variant relies on) Nearly opaque blobs, so that
  // the default threshold does stop segments.
  const Volume vol = make_phantom("blobs", {48, 48, 48}, 3);
  const TransferFunction opaque(
      {{0.0f, 0, 0, 0, 0}, {0.05f, 1, 1, 1, 0.9f}, {1.0f, 1, 1, 1, 0.9f}});
  RenderSettings never;
  never.termination = 2.0f;
  const Camera cam = orbit_camera(vol.bounds(), ViewSweep{4, 30.0f, 10.0f}, 1, 64, 64, 0.0f);
  const KdDecomposition kd(vol.bounds(), 8);
  RenderStats stopped, full;
  SegmentedRayCaster(vol, opaque, RenderSettings{}).render(cam, kd, &stopped);
  SegmentedRayCaster(vol, opaque, never).render(cam, kd, &full);
  REQUIRE(stopped.terminated > 0);
  REQUIRE(full.terminated == 0);
  REQUIRE(full.samples > stopped.samples);
  for (const float bad : {0.0f, -1.0f, std::nanf("")}) {
    RenderSettings s;
    s.termination = bad;
    REQUIRE_THROWS_AS(SegmentedRayCaster(vol, opaque, s), std::invalid_argument);
  }
}

TEST_CASE("the wrong visibility order is caught by the same comparison", "[render]") {
  const Volume vol = make_phantom("blobs", {48, 48, 48}, 3);
  const SegmentedRayCaster caster(vol, default_transfer_function("blobs"), RenderSettings{});
  const Camera cam = orbit_camera(vol.bounds(), ViewSweep{4, 30.0f, 10.0f}, 1, 64, 64, 0.0f);
  const Image whole = caster.render_whole(cam).to_dense();
  const KdDecomposition kd(vol.bounds(), 8);
  const auto segs = caster.render(cam, kd);
  std::vector<Image> dense;
  for (const auto& s : segs)
    dense.push_back(s.to_dense());
  auto order = kd.visibility(cam.direction).front_to_back(8);
  std::reverse(order.begin(), order.end());
  REQUIRE(max_abs_difference(composite_reference(dense, order), whole) > 1e-3);
}

TEST_CASE("k-d invariant: binary-swap partners own sibling halves of one split, n <= 1024",
          "[render][decomposition]") {
  const Box3 volume{{0, 0, 0}, {61, 40, 97}};
  for (int n = 1; n <= 1024; n *= 2) {
    const KdDecomposition kd(volume, n);
    long long total = 0;
    for (int r = 0; r < n; ++r)
      total += kd.leaf(r).voxels();
    REQUIRE(total == volume.voxels()); // leaves tile the volume (disjointness checked below)
    for (int r = 0; r < n; ++r)
      for (int k = 1; k <= kd.stages(); ++k) {
        const int bit = k - 1, partner = r ^ (1 << bit);
        const Box3 mine = kd.subtree(r, bit), theirs = kd.subtree(partner, bit);
        const Box3 parent = kd.subtree(r, bit + 1);
        REQUIRE(parent == kd.subtree(partner, bit + 1));
        // the two halves are the two sides of one plane on the level's axis
        const auto a = static_cast<std::size_t>(kd.axis_of_bit(bit));
        const Box3& low = (r >> bit) & 1 ? theirs : mine;
        const Box3& high = (r >> bit) & 1 ? mine : theirs;
        REQUIRE(low.hi[a] == high.lo[a]);
        REQUIRE(low.lo[a] == parent.lo[a]);
        REQUIRE(high.hi[a] == parent.hi[a]);
        for (std::size_t o = 0; o < 3; ++o)
          if (o != a) {
            REQUIRE(low.lo[o] == parent.lo[o]);
            REQUIRE(high.hi[o] == parent.hi[o]);
          }
      }
  }
}

TEST_CASE("front/back from the view direction matches depth along the rays",
          "[render][decomposition]") {
  const Box3 volume{{0, 0, 0}, {64, 64, 64}};
  const KdDecomposition kd(volume, 64);
  SplitMix64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    Vec3 d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const VisibilityOrder order = kd.visibility(d);
    const auto ftb = order.front_to_back(64);
    // Boxes of a k-d tree seen orthographically: an earlier box never lies behind a later one
    // along d where they overlap on screen; check on the centres of split-sharing neighbours.
    for (int r = 0; r < 64; ++r)
      for (int b = 0; b < 6; ++b) {
        const int p = r ^ (1 << b);
        const Box3 mine = kd.subtree(r, b), theirs = kd.subtree(p, b);
        double cm = 0, cp = 0;
        for (std::size_t a = 0; a < 3; ++a) {
          cm += d[a] * 0.5 * (mine.lo[a] + mine.hi[a]);
          cp += d[a] * 0.5 * (theirs.lo[a] + theirs.hi[a]);
        }
        const bool partner_in_front = order.partner_depth(r, b) == Depth::ReceivedInFront;
        if (std::fabs(cm - cp) > 1e-6) REQUIRE(partner_in_front == (cp < cm));
      }
  }
}

TEST_CASE("camera fit keeps the volume on screen at every view, at one scale", "[render][camera]") {
  const Box3 volume{{0, 0, 0}, {512, 512, 730}};
  const ViewSweep sweep{12, 15.0f, 0.0f};
  const float scale = orbit_camera(volume, sweep, 0, 512, 512, 0.0f).pixel_size;
  for (int v = 0; v < 12; ++v) {
    const Camera c = orbit_camera(volume, sweep, v, 512, 512, 0.0f);
    REQUIRE(c.pixel_size == scale);
    float xmin = 1e9f, xmax = -1e9f, ymin = 1e9f, ymax = -1e9f;
    for (int corner = 0; corner < 8; ++corner) {
      float px, py;
      c.project(
          {float(corner & 1 ? 512 : 0), float(corner & 2 ? 512 : 0), float(corner & 4 ? 730 : 0)},
          px, py);
      xmin = std::min(xmin, px), xmax = std::max(xmax, px), ymin = std::min(ymin, py),
      ymax = std::max(ymax, py);
    }
    REQUIRE(xmin >= 0.0f);
    REQUIRE(ymin >= 0.0f);
    REQUIRE(xmax <= 512.0f);
    REQUIRE(ymax <= 512.0f);
    // tight: some view uses nearly the full screen in one direction
    if (v == 0) REQUIRE(std::max(xmax - xmin, ymax - ymin) > 0.9f * 512.0f);
  }
  // direction is a unit vector, screen axes orthonormal
  const Camera c = orbit_camera(volume, sweep, 5, 512, 512, 0.0f);
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  REQUIRE(dot(c.direction, c.direction) == Approx(1.0f));
  REQUIRE(dot(c.direction, c.right) == Approx(0.0f).margin(1e-6));
  REQUIRE(dot(c.up, c.right) == Approx(0.0f).margin(1e-6));
}

TEST_CASE("sparse subimages round-trip and store only their spans", "[render]") {
  const auto scene = random_blob_scene(100, 80, 3, 9);
  for (const Image& im : scene) {
    const SparseSubimage s = SparseSubimage::from_image(im);
    REQUIRE(s.to_dense().pixels() == im.pixels());
    REQUIRE(s.nonblank() == im.count_nonblank());
    REQUIRE(s.mbr_area() <= s.br_area());
    REQUIRE(s.mbr_area() < static_cast<std::int64_t>(im.area()));
  }
}

namespace {
// A 40 x 40 x 20 volume holding an ellipsoid of voxels with radii 14, 14, 7 (a sphere of radius
// 14 once the z spacing is 2), seen from the side (view 0 looks along +x, screen up is +z) at
// one physical unit per pixel. Returns the footprint's width and height in pixels.
std::pair<int, int> side_footprint(const Spacing& spacing) {
  Volume vol(40, 40, 20, kCtValueMax, kCtStorageToHu);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const float x = (i + 0.5f - 20) / 14, y = (j + 0.5f - 20) / 14, z = (k + 0.5f - 10) / 7;
        vol.at(i, j, k) = x * x + y * y + z * z < 1.0f ? 1800 : 0;
      }
  vol.set_spacing(spacing);
  // in HU: opaque from about 200 HU (the ellipsoid is 776 HU, outside -1024 HU)
  const TransferFunction tf({{-1024, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {200, 1, 1, 1, 1}},
                            TfUnits::Value);
  const SegmentedRayCaster caster(vol, tf, RenderSettings{});
  const Camera cam = orbit_camera(vol.bounds(), ViewSweep{4, 0.0f, 0.0f}, 0, 64, 64, 1.0f, spacing);
  const Image img = caster.render_whole(cam).to_dense();
  int x0 = 64, x1 = -1, y0 = 64, y1 = -1;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      if (img.at(x, y).a > 0.5f) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
  return {x1 - x0 + 1, y1 - y0 + 1};
}
} // namespace

TEST_CASE("voxel spacing: an ellipsoid of voxels that is a sphere renders as a circle",
          "[render][spacing]") {
  const auto [w, h] = side_footprint({1.0f, 1.0f, 2.0f});
  INFO("with spacing 1 x 1 x 2: " << w << " x " << h << " pixels");
  REQUIRE(w == Approx(28).margin(2));
  REQUIRE(std::abs(w - h) <= 2);
  // the same voxels without the spacing are squashed to an ellipse, half as high
  const auto [w1, h1] = side_footprint({1.0f, 1.0f, 1.0f});
  INFO("without spacing: " << w1 << " x " << h1 << " pixels");
  REQUIRE(w1 == Approx(28).margin(2));
  REQUIRE(h1 == Approx(14).margin(2));
}

TEST_CASE("anisotropic spacing: segments still composite to the whole-volume render",
          "[render][spacing]") {
  Volume vol = make_phantom("skull", {48, 40, 24});
  vol.set_spacing({0.75f, 1.25f, 2.5f});
  const SegmentedRayCaster caster(vol, default_transfer_function("skull"), RenderSettings{});
  const ViewSweep sweep{6, 25.0f, 10.0f};
  for (int view : {0, 2, 5}) {
    const Camera cam = orbit_camera(vol.bounds(), sweep, view, 64, 64, 0.0f, vol.spacing());
    const Image whole = caster.render_whole(cam).to_dense();
    REQUIRE(whole.count_nonblank() > 300);
    for (int n : {2, 8, 64}) {
      const KdDecomposition kd(vol.bounds(), n);
      const double err =
          max_abs_difference(composite_segments(caster.render(cam, kd), kd, cam), whole);
      INFO("view " << view << " n " << n << ": max abs error " << err);
      REQUIRE(err <= 1e-4);
    }
  }
}

TEST_CASE("an elevation sweep and a tilt move the camera as asked", "[render][camera]") {
  const Box3 volume{{0, 0, 0}, {64, 64, 64}};
  ViewSweep sweep{3, 0.0f, 30.0f};
  sweep.path = ViewPath::Elevation;
  sweep.elevation_to_deg = 60.0f;
  const double pi = 3.14159265358979323846;
  for (int v = 0; v < 3; ++v) {
    const Camera c = orbit_camera(volume, sweep, v, 64, 64, 0.0f);
    INFO("view " << v);
    REQUIRE(c.direction[2] == Approx(-std::sin(30.0 * v * pi / 180.0)).margin(1e-6)); // 0, 30, 60
    REQUIRE(std::atan2(c.direction[1], c.direction[0]) == Approx(30.0 * pi / 180.0)); // azimuth
  }
  // a roll of 90 degrees turns screen right into the old up and up into the old left
  const Camera plain = orbit_camera(volume, ViewSweep{4, 20.0f, 0.0f}, 1, 64, 64, 1.0f);
  ViewSweep rolled{4, 20.0f, 0.0f};
  rolled.tilt_deg = 90.0f;
  const Camera tilted = orbit_camera(volume, rolled, 1, 64, 64, 1.0f);
  for (std::size_t a = 0; a < 3; ++a) {
    REQUIRE(tilted.direction[a] == plain.direction[a]);
    REQUIRE(tilted.right[a] == Approx(plain.up[a]).margin(1e-6));
    REQUIRE(tilted.up[a] == Approx(-plain.right[a]).margin(1e-6));
  }
}

TEST_CASE("a tilted view composites exactly and turns a square into a diamond", "[render]") {
  const Volume vol = make_phantom("cube", {64, 64, 64});
  const SegmentedRayCaster caster(vol, default_transfer_function("cube"), RenderSettings{});
  auto br_over_nonblank = [&](float tilt) {
    ViewSweep sweep{4, 0.0f, 0.0f};
    sweep.tilt_deg = tilt;
    const Camera cam = orbit_camera(vol.bounds(), sweep, 0, 96, 96, 1.0f);
    const SparseSubimage whole = caster.render_whole(cam);
    const KdDecomposition kd(vol.bounds(), 8);
    const double err =
        max_abs_difference(composite_segments(caster.render(cam, kd), kd, cam), whole.to_dense());
    REQUIRE(err <= 1e-4); // the depth order does not depend on the roll
    return double(whole.br_area()) / double(whole.nonblank());
  };
  REQUIRE(br_over_nonblank(0.0f) < 1.1);  // a square on screen fills its bounding rectangle
  REQUIRE(br_over_nonblank(45.0f) > 1.7); // a diamond fills half of it
}
