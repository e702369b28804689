// Scene inputs and the subimage cache: raw and NRRD volumes, cache hits, misses, invalidation.
#include "scene/io/volume_io.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/study/scene.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

using namespace sortlast;
using namespace sortlast::app;
using Catch::Matchers::Contains;
using sortlast::testing::TempDir;

namespace {
// A 6 x 5 x 4 volume with value 7 i + 11 j + 13 k, written as uint16 in the given byte order.
std::string write_raw16(const TempDir& dir, const std::string& name, bool big_endian) {
  std::string bytes;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        const unsigned v = 7u * i + 11u * j + 13u * k + 300u;
        const char lo = static_cast<char>(v & 0xFF), hi = static_cast<char>(v >> 8);
        bytes += big_endian ? std::string{hi, lo} : std::string{lo, hi};
      }
  return dir.write(name, bytes);
}
} // namespace

TEST_CASE("raw volumes load with their type and endianness", "[scene][volume-io]") {
  const TempDir dir("raw");
  for (bool big : {false, true}) {
    const Volume v = load_raw({write_raw16(dir, "v.raw", big),
                               {6, 5, 4},
                               VoxelType::U16,
                               big ? Endian::Big : Endian::Little,
                               0.0f});
    REQUIRE(v.value_max() == 65535.0f);
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 6; ++i)
          REQUIRE(v.at(i, j, k) == 7 * i + 11 * j + 13 * k + 300);
  }
  const std::string u8 = dir.write("u8.raw", std::string(24, '\x05'));
  REQUIRE(load_raw({u8, {2, 3, 4}, VoxelType::U8, Endian::Little, 0.0f}).at(1, 2, 3) == 5);
}

TEST_CASE("raw volume errors: size mismatch, unreadable file", "[scene][volume-io][bad-input]") {
  const TempDir dir("raw-bad");
  const std::string f = write_raw16(dir, "v.raw", false);
  REQUIRE_THROWS_WITH(load_raw({f, {6, 5, 5}, VoxelType::U16, Endian::Little, 0.0f}),
                      Contains("v.raw: holds 240 bytes") && Contains("need 300"));
  REQUIRE_THROWS_WITH(load_raw({f, {6, 5, 4}, VoxelType::U8, Endian::Little, 0.0f}),
                      Contains("need 120"));
  REQUIRE_THROWS_WITH(
      load_raw({dir.file("none.raw"), {1, 1, 1}, VoxelType::U8, Endian::Little, 0.0f}),
      Contains("none.raw: cannot open"));
  REQUIRE_THROWS_WITH(parse_voxel_type("int32"),
                      Contains("expected uint8, uint16, int16 or float32"));
  REQUIRE_THROWS_WITH(parse_endian("middle"), Contains("expected little or big"));
}

TEST_CASE("NRRD volumes load with attached and detached data", "[scene][volume-io]") {
  const TempDir dir("nrrd");
  std::string data;
  for (int i = 0; i < 2 * 3 * 2; ++i)
    data += static_cast<char>(i * 10);
  const std::string attached = dir.write(
      "a.nrrd",
      "NRRD0004\n# comment\ntype: uchar\ndimension: 3\nsizes: 2 3 2\nencoding: raw\n\n" + data);
  const Volume a = load_nrrd(attached);
  REQUIRE(a.nx() == 2);
  REQUIRE(a.ny() == 3);
  REQUIRE(a.at(1, 2, 1) == 110);
  dir.write("d.raw", data);
  const Volume d =
      load_nrrd(dir.write("d.nrrd", "NRRD0004\ntype: unsigned char\ndimension: 3\nsizes: 2 3 "
                                    "2\nencoding: raw\ndata file: d.raw\n"));
  REQUIRE(d.data() == a.data());
}

TEST_CASE("NRRD errors name the file and the field", "[scene][volume-io][bad-input]") {
  const TempDir dir("nrrd-bad");
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("x.nrrd", "P5\n")), Contains("x.nrrd: not a NRRD file"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("g.nrrd",
                          "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: hex\n\n")),
      Contains("g.nrrd: encoding 'hex' not supported"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("t.nrrd", "NRRD0004\ntype: double\ndimension: 3\nsizes: 2 2 2\n\n")),
      Contains("t.nrrd: type 'double' not supported"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("dim.nrrd", "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\n\n")),
      Contains("dimension is 2, expected 3"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("s.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n\nabc")),
      Contains("holds 3 bytes") && Contains("need 8"));
}

TEST_CASE("subimage cache: hit, miss on any change, invalidation, corrupt entries",
          "[scene][cache]") {
  const TempDir dir("cache");
  SceneSpec spec;
  spec.volume = "blobs";
  spec.size = {40, 40, 40};
  spec.width = spec.height = 48;
  spec.sweep.views = 4;
  const CacheOptions cache{true, dir.file("cache")};

  SceneRenderer first(spec, cache);
  const RenderedView miss = first.render(8, 1);
  REQUIRE_FALSE(miss.cache_hit);
  REQUIRE(std::filesystem::exists(miss.cache_file));
  SceneRenderer second(spec, cache);
  const RenderedView hit = second.render(8, 1);
  REQUIRE(hit.cache_hit);
  REQUIRE(hit.cache_file == miss.cache_file);
  for (int r = 0; r < 8; ++r)
    REQUIRE(hit.subimages[static_cast<std::size_t>(r)].to_dense().pixels() ==
            miss.subimages[static_cast<std::size_t>(r)].to_dense().pixels());

  // anything that determines the subimages changes the key
  auto key_with = [&](auto&& change) {
    SceneSpec s = spec;
    change(s);
    return SceneRenderer(s, cache).cache_key(8, 1);
  };
  const std::string key = first.cache_key(8, 1);
  REQUIRE(key_with([](SceneSpec& s) { s.seed = 2; }) != key);
  REQUIRE(key_with([](SceneSpec& s) { s.size = {40, 40, 41}; }) != key);
  REQUIRE(key_with([](SceneSpec& s) { s.width = 50; }) != key);
  REQUIRE(key_with([](SceneSpec& s) { s.step = 0.5f; }) != key);
  REQUIRE(key_with([](SceneSpec& s) { s.sweep.elevation_deg = 10; }) != key);
  REQUIRE(key_with([](SceneSpec& s) {
            s.transfer_function = {{0, 0, 0, 0, 0}, {1, 1, 1, 1, 0.5f}};
          }) != key);
  REQUIRE(first.cache_key(4, 1) != key);
  REQUIRE(first.cache_key(8, 2) != key);

  // a corrupt entry is reported and rendered again
  std::filesystem::resize_file(miss.cache_file, std::filesystem::file_size(miss.cache_file) / 2);
  SceneRenderer third(spec, cache);
  const RenderedView again = third.render(8, 1);
  REQUIRE_FALSE(again.cache_hit);
  REQUIRE(SceneRenderer(spec, cache).render(8, 1).cache_hit); // and repaired

  // disabled cache: renders, writes nothing
  const CacheOptions off{false, dir.file("off")};
  REQUIRE_FALSE(SceneRenderer(spec, off).render(2, 0).cache_hit);
  REQUIRE_FALSE(std::filesystem::exists(dir.file("off")));
}

TEST_CASE("cache keys of file volumes follow the file's content", "[scene][cache]") {
  const TempDir dir("cache-raw");
  SceneSpec spec;
  spec.volume = "raw";
  spec.raw = {write_raw16(dir, "v.raw", false), {6, 5, 4}, VoxelType::U16, Endian::Little, 0.0f};
  spec.width = spec.height = 16;
  const std::string before = SceneRenderer(spec, {true, dir.file("c")}).cache_key(2, 0);
  write_raw16(dir, "v.raw", true); // same size and name, other content
  REQUIRE(SceneRenderer(spec, {true, dir.file("c")}).cache_key(2, 0) != before);
}

TEST_CASE("cache keys follow spacing, rescale, voxel type and transfer function units",
          "[scene][cache]") {
  const TempDir dir("cache-keys");
  SceneSpec spec;
  spec.volume = "raw";
  spec.raw = {write_raw16(dir, "v.raw", false), {6, 5, 4}, VoxelType::U16, Endian::Little, 0.0f};
  spec.width = spec.height = 16;
  auto key_with = [&](auto&& change) {
    SceneSpec s = spec;
    change(s);
    return SceneRenderer(s, {true, dir.file("c")}).cache_key(2, 0);
  };
  const std::string key = key_with([](SceneSpec&) {});
  REQUIRE(key_with([](SceneSpec&) {}) == key); // deterministic
  REQUIRE(key_with([](SceneSpec& s) { s.raw.spacing = {1.0f, 1.0f, 2.0f}; }) != key);
  REQUIRE(key_with([](SceneSpec& s) { s.rescale = ValueMap{1.0, -1024.0}; }) != key);
  REQUIRE(key_with([](SceneSpec& s) { s.raw.type = VoxelType::I16; }) != key);
  REQUIRE(key_with([](SceneSpec& s) {
            s.transfer_function = {{0, 0, 0, 0, 0}, {1, 1, 1, 1, 0.5f}};
          }) != key_with([](SceneSpec& s) {
            s.transfer_function = {{0, 0, 0, 0, 0}, {1, 1, 1, 1, 0.5f}};
            s.tf_units = TfUnits::Value;
          }));

  // a detached NRRD: the key follows the data file and the header's spacing
  std::string data(6 * 5 * 4, '\x07');
  dir.write("d.raw", data);
  const std::string head = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 5 4\nencoding: "
                           "raw\ndata file: d.raw\n";
  SceneSpec nrrd;
  nrrd.volume = "nrrd";
  nrrd.volume_file = dir.write("d.nhdr", head);
  nrrd.width = nrrd.height = 16;
  auto nrrd_key = [&] { return SceneRenderer(nrrd, {true, dir.file("c")}).cache_key(2, 0); };
  const std::string k0 = nrrd_key();
  data[3] = '\x09';
  dir.write("d.raw", data);
  const std::string k1 = nrrd_key();
  REQUIRE(k1 != k0);
  dir.write("d.nhdr", head + "spacings: 1 1 3\n");
  REQUIRE(nrrd_key() != k1);
}
