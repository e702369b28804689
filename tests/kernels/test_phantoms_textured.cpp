// The textured phantoms (belly-v3, skull-v3) against the piecewise-constant ones they extend:
// determinism, the old names' voxels unchanged, texture inside tissues, and what a compositor
// sees through a clinical preset (blank pixels inside bounding rectangles and row spans).
#include "scene/decomposition.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "scene/raycast.hpp"
#include "scene/transfer_function.hpp"
#include "tools/study/scene.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>

using namespace sortlast;

namespace {
std::uint64_t checksum(const Volume& v) {
  return app::fnv1a64(v.data().data(), v.data().size() * sizeof(std::uint16_t));
}

// Mean and standard deviation (HU) of a cube of voxels of half side r around (i, j, k).
std::pair<double, double> stats(const Volume& v, int i, int j, int k, int r) {
  double s = 0, s2 = 0, n = 0;
  for (int c = k - r; c <= k + r; ++c)
    for (int b = j - r; b <= j + r; ++b)
      for (int a = i - r; a <= i + r; ++a) {
        const double hu = v.to_value()(v.at(a, b, c));
        s += hu;
        s2 += hu * hu;
        ++n;
      }
  const double mean = s / n;
  return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean))};
}

// Index of reference-frame coordinate q (a 512-wide frame centred at 0) on an axis of `dim`
// voxels and reference length `ref`.
int index_of(float q, int dim, float ref) {
  return static_cast<int>((q / ref + 0.5f) * dim);
}

struct Blank {
  double nonblank = 0, br = 0, mbr = 0;
  double in_br() const { return 1.0 - nonblank / br; }
  double in_mbr() const { return 1.0 - nonblank / mbr; }
};

// Sums over the subimages of n processors at a few views around the body.
Blank blank_pixels(const std::string& phantom, const TransferFunction& tf, int n) {
  const std::array<int, 3> dims{128, 128, 182};
  const Volume vol = make_phantom(phantom, dims, 1);
  const SegmentedRayCaster caster(vol, tf, RenderSettings{});
  const KdDecomposition kd(vol.bounds(), n);
  const ViewSweep sweep{4, 0.0f, 0.0f};
  Blank b;
  for (int view = 0; view < 4; ++view) {
    const Camera cam = orbit_camera(vol.bounds(), sweep, view, 128, 128, 0.0f);
    for (const SparseSubimage& s : caster.render(cam, kd)) {
      b.nonblank += double(s.nonblank());
      b.br += double(s.br_area());
      b.mbr += double(s.mbr_area());
    }
  }
  return b;
}
} // namespace

TEST_CASE("textured phantoms are deterministic in their seed", "[phantoms]") {
  for (const std::string name : {"belly-v3", "skull-v3"}) {
    INFO(name);
    const std::array<int, 3> dims{40, 36, 50};
    const Volume a = make_phantom(name, dims, 7, 2);
    const Volume b = make_phantom(name, dims, 7, 1); // thread count does not matter
    const Volume c = make_phantom(name, dims, 8, 2);
    REQUIRE(a.data() == b.data());
    REQUIRE(a.data() != c.data());
    REQUIRE(a.to_value() == kCtStorageToHu);
  }
}

TEST_CASE("the old phantom names keep the old voxels", "[phantoms]") {
  // checksums of the piecewise-constant phantoms taken before the textured ones were added
  const std::array<int, 3> dims{40, 36, 50};
  for (const std::string name : {"belly", "belly-v2"})
    REQUIRE(fmt::format("{:016x}", checksum(make_phantom(name, dims, 1))) == "da68296b1008d6a3");
  for (const std::string name : {"skull", "skull-v2"})
    REQUIRE(fmt::format("{:016x}", checksum(make_phantom(name, dims, 1))) == "1e604e683482306b");
  REQUIRE(phantom_default_dims("belly-v3") == phantom_default_dims("belly"));
  REQUIRE(phantom_default_dims("skull-v3") == phantom_default_dims("skull"));
}

TEST_CASE("textured phantoms have texture inside a tissue", "[phantoms]") {
  const std::array<int, 3> dims{128, 128, 182};
  // the liver: v3 centre (-105, -5, 215) in its 512 x 512 x 730 frame, v2 at (-0.45, -0.05, 0.45)
  const Volume v3 = make_phantom("belly-v3", dims, 1);
  const auto [mean3, sd3] =
      stats(v3, index_of(-105, 128, 512), index_of(-5, 128, 512), index_of(215, 182, 730), 3);
  INFO(fmt::format("belly-v3 liver: mean {:.1f} HU, sd {:.1f} HU", mean3, sd3));
  REQUIRE(mean3 > 60.0);
  REQUIRE(mean3 < 160.0);
  REQUIRE(sd3 > 3.0);
  const Volume v2 = make_phantom("belly", dims, 1);
  const auto [mean2, sd2] = stats(v2, 35, 61, 132, 3);
  REQUIRE(mean2 == 60.0); // the old liver, exactly constant
  REQUIRE(sd2 == 0.0);
  // skull-v3: the skull's diploe varies; scan a row through the parietal bone for bone values
  const Volume s3 = make_phantom("skull-v3", {128, 128, 112}, 1);
  int bone = 0, trabecular = 0;
  for (int i = 0; i < 64; ++i) {
    const double hu = s3.to_value()(s3.at(i, 64, 70));
    bone += hu > 1000.0;
    trabecular += hu > 150.0 && hu < 900.0;
  }
  REQUIRE(bone >= 1);
  REQUIRE(trabecular >= 1);
}

TEST_CASE("through the vessels preset belly-v3 leaves blank pixels inside BRs and spans",
          "[phantoms]") {
  const Blank v3 = blank_pixels("belly-v3", transfer_function_preset("ct-vessels-bone"), 8);
  INFO(fmt::format("belly-v3, ct-vessels-bone, n = 8: blank {:.1f} % of BR, {:.1f} % of MBR",
                   100 * v3.in_br(), 100 * v3.in_mbr()));
  REQUIRE(v3.nonblank > 1000);
  REQUIRE(v3.in_br() > 0.2);
  REQUIRE(v3.in_mbr() > 0.1);
  // the old belly with its default function: every span is full (what issue 8 is about)
  const Blank v2 = blank_pixels("belly", default_transfer_function("belly"), 8);
  INFO(fmt::format("belly, default, n = 8: blank {:.1f} % of BR, {:.1f} % of MBR", 100 * v2.in_br(),
                   100 * v2.in_mbr()));
  REQUIRE(v2.nonblank > 1000);
  REQUIRE(v2.in_mbr() == 0.0);
  REQUIRE(v2.in_br() < 0.05);
}
