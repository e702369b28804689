// Volume files: every voxel type and byte order, raw/gzip NRRD (attached and detached),
// MetaImage .mha/.mhd (compressed and not), spacing, and the bad inputs a real data set can
// bring (truncated or corrupt gzip, wrong sizes, absurd dimensions, unknown types, missing
// files, directories). Every error must be one line naming the file and the problem.
#include "scene/io/volume_io.hpp"
#include "tests/support/memory_limit.hpp"
#include "tests/support/temp_dir.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <zlib.h>

using namespace sortlast;
using Catch::Matchers::Contains;
using sortlast::testing::TempDir;

namespace {
constexpr int NX = 3, NY = 4, NZ = 2;
constexpr int kVoxels = NX * NY * NZ;

// Test values per type, index i = x + NX (y + NY z): spanning the type's range.
double value_of(VoxelType t, int i) {
  switch (t) {
  case VoxelType::U8:
    return (i * 11) % 256;
  case VoxelType::U16:
    return 1000 + i * 2711;
  case VoxelType::I16:
    return -1024 + i * 173 - (i == 5 ? 30000 : 0);
  case VoxelType::F32:
    return -1.5 + i * 0.25;
  }
  return 0;
}

std::string encode(VoxelType t, Endian e) {
  std::string out;
  for (int i = 0; i < kVoxels; ++i) {
    unsigned char b[4];
    int n = 0;
    std::uint32_t bits = 0;
    if (t == VoxelType::U8) {
      n = 1;
      bits = static_cast<std::uint32_t>(value_of(t, i));
    } else if (t == VoxelType::U16 || t == VoxelType::I16) {
      n = 2;
      bits = static_cast<std::uint16_t>(static_cast<int>(value_of(t, i)));
    } else {
      n = 4;
      const float f = static_cast<float>(value_of(t, i));
      std::memcpy(&bits, &f, 4);
    }
    for (int k = 0; k < n; ++k)
      b[e == Endian::Little ? k : n - 1 - k] = static_cast<unsigned char>(bits >> (8 * k));
    out.append(reinterpret_cast<char*>(b), static_cast<std::size_t>(n));
  }
  return out;
}

// The volume's value (to_value of the stored voxel) at index i.
double loaded_value(const Volume& v, int i) {
  return v.to_value()(v.at(i % NX, (i / NX) % NY, i / (NX * NY)));
}

void require_values(const Volume& v, VoxelType t) {
  REQUIRE(v.dims() == std::array<int, 3>{NX, NY, NZ});
  // float32 is quantised to 16 bits over its range (6 here): half a quantum is < 5e-5
  const double tol = t == VoxelType::F32 ? 6.0 / 65535 : 0.0;
  for (int i = 0; i < kVoxels; ++i) {
    INFO("voxel " << i);
    REQUIRE(std::fabs(loaded_value(v, i) - value_of(t, i)) <= tol);
  }
}

std::string deflate_as(const std::string& data, int window_bits) {
  z_stream zs{};
  REQUIRE(deflateInit2(&zs, 6, Z_DEFLATED, window_bits, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  std::string out(deflateBound(&zs, data.size()) + 32, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  zs.avail_in = static_cast<uInt>(data.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  REQUIRE(deflate(&zs, Z_FINISH) == Z_STREAM_END);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}
std::string gzip(const std::string& data) {
  return deflate_as(data, 15 + 16);
}
std::string zlib(const std::string& data) {
  return deflate_as(data, 15);
}

const char* nrrd_type(VoxelType t) {
  switch (t) {
  case VoxelType::U8:
    return "uchar";
  case VoxelType::U16:
    return "unsigned short";
  case VoxelType::I16:
    return "short";
  case VoxelType::F32:
    return "float";
  }
  return "";
}
const char* met_type(VoxelType t) {
  switch (t) {
  case VoxelType::U8:
    return "MET_UCHAR";
  case VoxelType::U16:
    return "MET_USHORT";
  case VoxelType::I16:
    return "MET_SHORT";
  case VoxelType::F32:
    return "MET_FLOAT";
  }
  return "";
}

std::string nrrd_header(VoxelType t, Endian e, const std::string& encoding,
                        const std::string& extra = "") {
  return std::string("NRRD0004\n# test\ntype: ") + nrrd_type(t) +
         "\ndimension: 3\nsizes: 3 4 2\nencoding: " + encoding +
         "\nendian: " + (e == Endian::Little ? "little" : "big") + "\n" + extra;
}

std::string mha_header(VoxelType t, Endian e, bool compressed, const std::string& data_file,
                       const std::string& extra = "") {
  return std::string("ObjectType = Image\nNDims = 3\nBinaryData = True\n") +
         "BinaryDataByteOrderMSB = " + (e == Endian::Big ? "True" : "False") +
         "\nCompressedData = " + (compressed ? "True" : "False") +
         "\nDimSize = 3 4 2\nElementSpacing = 0.5 0.75 2.5\n" + extra +
         "ElementType = " + met_type(t) + "\nElementDataFile = " + data_file + "\n";
}

const VoxelType kTypes[] = {VoxelType::U8, VoxelType::U16, VoxelType::I16, VoxelType::F32};
const Endian kEndians[] = {Endian::Little, Endian::Big};
} // namespace

TEST_CASE("raw files: every voxel type in both byte orders", "[volume-io]") {
  const TempDir dir("vio-raw");
  for (VoxelType t : kTypes)
    for (Endian e : kEndians) {
      INFO(voxel_type_name(t) << (e == Endian::Big ? " big" : " little"));
      const std::string f = dir.write("v.raw", encode(t, e));
      const Volume v = load_raw({f, {NX, NY, NZ}, t, e, 0.0f, {1.0f, 2.0f, 3.0f}});
      require_values(v, t);
      REQUIRE(v.spacing() == Spacing{1.0f, 2.0f, 3.0f});
    }
}

TEST_CASE("stored values follow the one value convention", "[volume-io]") {
  const TempDir dir("vio-conv");
  const Volume i16 = load_raw(
      {dir.write("a.raw", encode(VoxelType::I16, Endian::Little)), {NX, NY, NZ}, VoxelType::I16});
  REQUIRE(i16.to_value() == ValueMap{1.0, -32768.0}); // lossless offset
  REQUIRE(i16.value_max() == 65535.0f);
  REQUIRE(i16.at(0, 0, 0) == 32768 - 1024);
  const Volume u8 = load_raw(
      {dir.write("b.raw", encode(VoxelType::U8, Endian::Little)), {NX, NY, NZ}, VoxelType::U8});
  REQUIRE(u8.to_value() == ValueMap{1.0, 0.0});
  REQUIRE(u8.value_max() == 255.0f);
  const Volume f32 = load_raw(
      {dir.write("c.raw", encode(VoxelType::F32, Endian::Little)), {NX, NY, NZ}, VoxelType::F32});
  // the float range [-1.5, 4.25] maps onto 0..65535
  REQUIRE(f32.at(0, 0, 0) == 0);
  REQUIRE(f32.at(NX - 1, NY - 1, NZ - 1) == 65535);
  REQUIRE(f32.to_value().intercept == Approx(-1.5));
  REQUIRE(f32.to_value().slope == Approx(5.75 / 65535));
  REQUIRE_THROWS_WITH(
      load_raw({dir.file("a.raw"), {NX, NY, NZ}, VoxelType::I16, Endian::Little, 4095.0f}),
      Contains("a.raw: value_max applies to uint8 and uint16 data only"));
}

TEST_CASE("NRRD: every type, raw and gzip, attached and detached", "[volume-io]") {
  const TempDir dir("vio-nrrd");
  for (VoxelType t : kTypes)
    for (Endian e : kEndians) {
      INFO(voxel_type_name(t) << (e == Endian::Big ? " big" : " little"));
      const std::string data = encode(t, e);
      require_values(load_nrrd(dir.write("a.nrrd", nrrd_header(t, e, "raw") + "\n" + data)), t);
      require_values(load_nrrd(dir.write("g.nrrd", nrrd_header(t, e, "gzip") + "\n" + gzip(data))),
                     t);
      dir.write("d.raw", data);
      require_values(load_nrrd(dir.write("d.nhdr", nrrd_header(t, e, "raw", "data file: d.raw\n"))),
                     t);
      dir.write("d.raw.gz", gzip(data));
      require_values(
          load_nrrd(dir.write("dg.nhdr", nrrd_header(t, e, "gz", "data file: d.raw.gz\n"))), t);
    }
}

TEST_CASE("NRRD spacing from spacings or space directions", "[volume-io]") {
  const TempDir dir("vio-spacing");
  const std::string data = encode(VoxelType::U8, Endian::Little);
  const Volume a = load_nrrd(dir.write(
      "a.nrrd",
      nrrd_header(VoxelType::U8, Endian::Little, "raw", "spacings: 0.5 0.5 2\n") + "\n" + data));
  REQUIRE(a.spacing() == Spacing{0.5f, 0.5f, 2.0f});
  // the spacing is each axis vector's length (here (0, 3, 4) has length 5)
  const Volume b =
      load_nrrd(dir.write("b.nrrd", nrrd_header(VoxelType::U8, Endian::Little, "raw",
                                                "space: left-posterior-superior\nspace directions: "
                                                "(0.9570312,0,0) (0, 3,4) (0,0,1.5)\n") +
                                        "\n" + data));
  REQUIRE(b.spacing()[0] == Approx(0.9570312f));
  REQUIRE(b.spacing()[1] == Approx(5.0f));
  REQUIRE(b.spacing()[2] == Approx(1.5f));
  const Volume c = load_nrrd(
      dir.write("c.nrrd", nrrd_header(VoxelType::U8, Endian::Little, "raw") + "\n" + data));
  REQUIRE(c.spacing() == Spacing{1.0f, 1.0f, 1.0f}); // none given
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("s.nrrd", nrrd_header(VoxelType::U8, Endian::Little,
                                                                "raw", "spacings: 1 -2 1\n") +
                                                        "\n" + data)),
                      Contains("s.nrrd: spacings: '-2' is not a positive number"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("sd.nrrd", nrrd_header(VoxelType::U8, Endian::Little, "raw",
                                                 "space directions: (1,0,0) none (0,0,1)\n") +
                                         "\n" + data)),
      Contains("sd.nrrd: space directions") && Contains("expected 3"));
}

TEST_CASE("MetaImage .mha and .mhd, compressed and not, both byte orders", "[volume-io]") {
  const TempDir dir("vio-mha");
  for (VoxelType t : kTypes)
    for (Endian e : kEndians) {
      INFO(voxel_type_name(t) << (e == Endian::Big ? " big" : " little"));
      const std::string data = encode(t, e);
      const Volume local =
          load_metaimage(dir.write("a.mha", mha_header(t, e, false, "LOCAL") + data));
      require_values(local, t);
      REQUIRE(local.spacing() == Spacing{0.5f, 0.75f, 2.5f});
      const std::string z = zlib(data);
      require_values(
          load_metaimage(dir.write(
              "c.mha", mha_header(t, e, true, "LOCAL",
                                  "CompressedDataSize = " + std::to_string(z.size()) + "\n") +
                           z)),
          t);
      dir.write("v.raw", data);
      require_values(load_metaimage(dir.write("v.mhd", mha_header(t, e, false, "v.raw"))), t);
      dir.write("v.zraw", z);
      require_values(load_metaimage(dir.write("z.mhd", mha_header(t, e, true, "v.zraw"))), t);
    }
  // ElementSize stands in for a missing ElementSpacing; load_volume_file goes by extension
  const std::string data = encode(VoxelType::U8, Endian::Little);
  std::string h = mha_header(VoxelType::U8, Endian::Little, false, "LOCAL");
  h.replace(h.find("ElementSpacing"), std::string("ElementSpacing").size(), "ElementSize");
  REQUIRE(load_volume_file(dir.write("e.mha", h + data)).spacing() == Spacing{0.5f, 0.75f, 2.5f});
}

TEST_CASE("bad compressed data: truncated, corrupt, wrong size", "[volume-io][bad-input]") {
  const TempDir dir("vio-bad-gz");
  const std::string data = encode(VoxelType::U16, Endian::Little);
  const std::string gz = gzip(data);
  const std::string head = nrrd_header(VoxelType::U16, Endian::Little, "gzip") + "\n";
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("trunc.nrrd", head + gz.substr(0, gz.size() / 2))),
                      Contains("trunc.nrrd: compressed data truncated"));
  std::string bad = gz;
  for (std::size_t i = 12; i < bad.size() - 8; ++i)
    bad[i] = static_cast<char>(bad[i] ^ 0x5A);
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("corrupt.nrrd", head + bad)),
                      Contains("corrupt.nrrd: corrupt compressed data"));
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("garbage.nrrd", head + "this is not gzip at all")),
                      Contains("garbage.nrrd: corrupt compressed data"));
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("short.nrrd", head + gzip(data.substr(0, 10)))),
                      Contains("short.nrrd: compressed data holds 10 bytes") &&
                          Contains("need 48"));
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("long.nrrd", head + gzip(data + "xx"))),
                      Contains("long.nrrd: compressed data holds more than the 48 bytes"));
  // a MetaImage whose CompressedDataSize promises more than the file holds
  const std::string z = zlib(data);
  REQUIRE_THROWS_WITH(
      load_metaimage(dir.write("cds.mha", mha_header(VoxelType::U16, Endian::Little, true, "LOCAL",
                                                     "CompressedDataSize = 9999\n") +
                                              z)),
      Contains("cds.mha: CompressedDataSize 9999") && Contains("truncated"));
  REQUIRE_THROWS_WITH(
      load_metaimage(dir.write("ct.mha", mha_header(VoxelType::U16, Endian::Little, true, "LOCAL") +
                                             z.substr(0, z.size() - 5))),
      Contains("ct.mha: compressed data truncated"));
}

TEST_CASE("bad sizes: wrong byte count, overflowing or oversized dimensions",
          "[volume-io][bad-input]") {
  const TempDir dir("vio-bad-size");
  // the same messages on every machine: 64 GiB holds the 12 and 10 GiB volumes below, so the
  // voxel and compression-ratio limits are what refuses them
  const sortlast::testing::MemoryLimit limit("64G");
  const std::string data = encode(VoxelType::U16, Endian::Little);
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("w.nrrd",
                          nrrd_header(VoxelType::U16, Endian::Little, "raw") + "\n" + data + "x")),
      Contains("w.nrrd: holds 49 bytes of voxel data") && Contains("need 48"));
  REQUIRE_THROWS_WITH(
      load_metaimage(dir.write("w.mha", mha_header(VoxelType::U16, Endian::Little, false, "LOCAL") +
                                            data.substr(1))),
      Contains("w.mha: holds 47 bytes") && Contains("need 48"));
  REQUIRE_THROWS_WITH(load_raw({dir.write("w.raw", data), {NX, NY, NZ + 1}, VoxelType::U16}),
                      Contains("w.raw: holds 48 bytes") && Contains("need 72"));
  // sizes whose byte count would overflow 64 bits, or exceed 2^31 voxels: rejected before
  // anything is allocated (the file holds only a few bytes)
  const std::string huge = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4294967296 4294967296 "
                           "4294967296\nencoding: raw\n\nabc";
  REQUIRE_THROWS_WITH(load_nrrd(dir.write("o.nrrd", huge)),
                      Contains("o.nrrd: sizes 4294967296 x") && Contains("[1, 2^31]"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("big.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2048 2048 "
                                      "1024\nencoding: gzip\n\nabc")),
      Contains("big.nrrd: sizes 2048 x 2048 x 1024") && Contains(": more than 2^31 voxels"));
  // under the voxel limit, but far more than 3 compressed bytes could ever hold
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("ratio.nrrd", "NRRD0004\ntype: float\ndimension: 3\nsizes: 1024 1024 "
                                        "1024\nencoding: gzip\n\nabc")),
      Contains("ratio.nrrd: 3 bytes of compressed data cannot hold"));
  REQUIRE_THROWS_WITH(
      load_metaimage(dir.write("o.mha", "NDims = 3\nDimSize = 65536 65536 65536\nElementType = "
                                        "MET_UCHAR\nElementDataFile = LOCAL\nabc")),
      Contains("o.mha: DimSize 65536 x 65536 x 65536 of uint8 voxels: reading it needs about "
               "768.0 TiB, more than"));
  REQUIRE_THROWS_WITH(
      load_metaimage(dir.write("neg.mha", "NDims = 3\nDimSize = 2 0 2\nElementType = "
                                          "MET_UCHAR\nElementDataFile = LOCAL\nabc")),
      Contains("neg.mha: DimSize 2 x 0 x 2: each extent must be in [1, 2^31]"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("few.nrrd",
                          "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n\nab")),
      Contains("few.nrrd: sizes '2 2': expected 3 positive integers"));
}

TEST_CASE("bad headers: unknown types and encodings, missing files, directories",
          "[volume-io][bad-input]") {
  const TempDir dir("vio-bad-head");
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("t.nrrd", "NRRD0004\ntype: int64\ndimension: 3\nsizes: 2 2 2\n\n")),
      Contains("t.nrrd: type 'int64' not supported"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write(
          "e.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: bzip2\n\n")),
      Contains("e.nrrd: encoding 'bzip2' not supported"));
  REQUIRE_THROWS_WITH(load_metaimage(dir.write("t.mha", "NDims = 3\nDimSize = 2 2 2\nElementType = "
                                                        "MET_DOUBLE\nElementDataFile = LOCAL\n")),
                      Contains("t.mha: ElementType 'MET_DOUBLE' not supported"));
  REQUIRE_THROWS_WITH(load_metaimage(dir.write("n.mha", "NDims = 3\nDimSize = 2 2 2\n")),
                      Contains("n.mha: no ElementDataFile"));
  REQUIRE_THROWS_WITH(load_metaimage(dir.write("x.mha", "NRRD0004\n")),
                      Contains("x.mha: line 1: expected 'Key = Value'"));
  REQUIRE_THROWS_WITH(load_volume_file(dir.write("v.vtk", "")),
                      Contains("v.vtk: unknown volume file extension (expected"));
  // missing files: the volume itself, and a detached data file
  REQUIRE_THROWS_WITH(load_nrrd(dir.file("none.nrrd")),
                      Contains("none.nrrd: cannot open") && Contains("no such file"));
  REQUIRE_THROWS_WITH(load_metaimage(dir.file("none.mha")), Contains("none.mha: cannot open"));
  REQUIRE_THROWS_WITH(load_raw({dir.file("none.raw"), {1, 1, 1}, VoxelType::U8}),
                      Contains("none.raw: cannot open"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("d.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: "
                                    "raw\ndata file: gone.raw\n")),
      Contains("gone.raw: cannot open NRRD data file"));
  REQUIRE_THROWS_WITH(load_metaimage(dir.write("d.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = "
                                                        "MET_UCHAR\nElementDataFile = gone.raw\n")),
                      Contains("gone.raw: cannot open data file"));
  // a directory where a file should be
  std::filesystem::create_directories(dir.file("dir.nrrd"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.file("dir.nrrd")),
      Contains("dir.nrrd: cannot read volume file: not a regular file (a directory)"));
  std::filesystem::create_directories(dir.file("dir.mha"));
  REQUIRE_THROWS_WITH(load_metaimage(dir.file("dir.mha")), Contains("dir.mha: cannot read"));
  std::filesystem::create_directories(dir.file("dir.raw"));
  REQUIRE_THROWS_WITH(load_raw({dir.file("dir.raw"), {1, 1, 1}, VoxelType::U8}),
                      Contains("dir.raw: cannot read volume file: not a regular file"));
  std::filesystem::create_directories(dir.file("sub"));
  REQUIRE_THROWS_WITH(
      load_nrrd(dir.write("ds.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: "
                                     "raw\ndata file: sub\n")),
      Contains("sub: cannot read NRRD data file: not a regular file"));
}

TEST_CASE("errors are one line", "[volume-io][bad-input]") {
  const TempDir dir("vio-one-line");
  const std::string files[] = {
      dir.write("a.nrrd",
                "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\n\nxx"),
      dir.write("b.mha", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_SHORT\nCompressedData = "
                         "True\nElementDataFile = LOCAL\nxx"),
  };
  for (const std::string& f : files) {
    try {
      load_volume_file(f);
      FAIL("no error for " << f);
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      INFO(msg);
      REQUIRE(msg.rfind(f + ": ", 0) == 0);
      REQUIRE(msg.find('\n') == std::string::npos);
    }
  }
}
