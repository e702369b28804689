// Real CT volumes (label `realdata`): the head and chest CT in ../shared/data, which are not part
// of the project (see that folder's README). Each test skips, with a warning saying so, where
// the folder is absent (a user's own clone); tools/get-ct.sh makes the head CT from Debian.
#include "scene/io/volume_io.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>

using namespace sortlast;
using namespace sortlast::app;

namespace {
std::string shared_data() {
  return (std::filesystem::path(SORTLAST_SOURCE_DIR) / ".." / "shared" / "data")
      .lexically_normal()
      .string();
}

// False (after a warning) when the real data is not there.
bool have(const std::string& file) {
  if (std::filesystem::exists(file)) return true;
  WARN("SKIPPED: " << file
                   << " not found; the realdata tests need ../shared/data beside the "
                      "project (or run tools/get-ct.sh for the head CT)");
  return false;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Renders a scenario's scene at 128 x 128, n = 8, view 0, without the cache.
void render_reduced(const std::string& scenario) {
  Scenario sc = load_scenario(scenario);
  sc.scene.width = sc.scene.height = 128;
  SceneRenderer renderer(sc.scene, CacheOptions{false, ""});
  const auto t0 = std::chrono::steady_clock::now();
  const RenderedView v = renderer.render(8, 0);
  std::uint64_t nonblank = 0;
  int nonempty = 0;
  for (const SparseSubimage& s : v.subimages) {
    nonblank += s.nonblank();
    nonempty += s.nonblank() > 0 ? 1 : 0;
    REQUIRE(s.mbr_area() <= s.br_area()); // sparse: only the spans are stored
    REQUIRE(s.br_area() < 128 * 128);     // each block covers part of the screen only
  }
  WARN(scenario << ": 128 x 128, n = 8, view 0 in " << seconds_since(t0) << " s: " << nonblank
                << " non-blank pixels over " << nonempty << " of 8 subimages");
  REQUIRE(nonempty >= 6);
  REQUIRE(nonblank > 128 * 128 / 20);
}
} // namespace

TEST_CASE("head CT loads: int16 HU, gzip NRRD, anisotropic (needs ../shared/data)", "[realdata]") {
  const std::string file = shared_data() + "/cranium-ct.nrrd";
  if (!have(file)) return;
  const auto t0 = std::chrono::steady_clock::now();
  const Volume v = load_nrrd(file);
  WARN(file << " loaded in " << seconds_since(t0) << " s");
  REQUIRE(v.dims() == std::array<int, 3>{256, 256, 108});
  REQUIRE(v.spacing()[0] == Approx(0.9570312f));
  REQUIRE(v.spacing()[1] == Approx(0.9570312f));
  REQUIRE(v.spacing()[2] == Approx(1.5f));
  const auto [lo, hi] = std::minmax_element(v.data().begin(), v.data().end());
  REQUIRE(v.to_value()(*lo) == -1024.0);
  REQUIRE(v.to_value()(*hi) == Approx(2986.0).margin(20.0));
}

TEST_CASE("chest CT loads: uint8 windowed, detached NRRD (needs ../shared/data)", "[realdata]") {
  const std::string file = shared_data() + "/chest-ct.nhdr";
  if (!have(file)) return;
  const auto t0 = std::chrono::steady_clock::now();
  const Volume v = load_nrrd(file);
  WARN(file << " loaded in " << seconds_since(t0) << " s");
  REQUIRE(v.dims() == std::array<int, 3>{256, 256, 133});
  REQUIRE(v.spacing() == Spacing{1.40625f, 1.40625f, 2.5f});
  REQUIRE(v.value_max() == 255.0f);
  // windowed data: most voxels are near 0 (README: about 88 % below 16)
  const auto low = std::count_if(v.data().begin(), v.data().end(), [](auto s) { return s < 16; });
  REQUIRE(double(low) / double(v.size()) == Approx(0.88).margin(0.03));
}

TEST_CASE("head CT scene renders sparse subimages (needs ../shared/data)", "[realdata]") {
  if (!have(shared_data() + "/cranium-ct.nrrd")) return;
  render_reduced(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/cranium-ct.toml");
}

TEST_CASE("chest CT scene renders sparse subimages (needs ../shared/data)", "[realdata]") {
  if (!have(shared_data() + "/chest-ct.nhdr")) return;
  render_reduced(std::string(SORTLAST_SOURCE_DIR) + "/scenarios/chest-ct.toml");
}
