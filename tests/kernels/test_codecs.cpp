// The byte codecs (zlib, LZ4) after BR/MBR: names, exact final images, message sizes against the
// libraries called here directly on the same packed buffers, their counters, the cost model's
// charge for them, the calibration keys and the work trace's new fields.
#include "compositing/codecs/codec.hpp"
#include "compositing/inprocess.hpp"
#include "compositing/schedules/registry.hpp"
#include "sim/model/cost_model.hpp"
#include "tests/support/naive.hpp"
#include "tests/support/orders.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/study/scenario.hpp"
#include "tools/study/trace_io.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <lz4.h>
#include <map>
#include <nlohmann/json.hpp>
#include <zlib.h>

using namespace sortlast;
using Catch::Matchers::Contains;
using sortlast::testing::TempDir;

namespace {
// The library's own answer for `bytes` bytes, without going through codec.cpp.
std::uint64_t library_size(Codec codec, const void* data, std::size_t bytes) {
  if (codec == Codec::Zlib) {
    std::vector<Bytef> out(compressBound(static_cast<uLong>(bytes)));
    uLongf size = out.size();
    REQUIRE(compress2(out.data(), &size, static_cast<const Bytef*>(data), static_cast<uLong>(bytes),
                      Z_BEST_SPEED) == Z_OK);
    return size;
  }
  std::vector<char> out(static_cast<std::size_t>(LZ4_compressBound(static_cast<int>(bytes))));
  const int size = LZ4_compress_default(static_cast<const char*>(data), out.data(),
                                        static_cast<int>(bytes), static_cast<int>(out.size()));
  REQUIRE(size > 0);
  return static_cast<std::uint64_t>(size);
}

OrderForTree mixed() {
  return sortlast::testing::mixed_order();
}
} // namespace

TEST_CASE("zlib and LZ4 methods are named like the others", "[codec][methods]") {
  REQUIRE(method_by_name("BSLMBR-zlib").canonical() == "bswap-interleaved-MBR-zlib");
  REQUIRE(method_by_name("BSLMBR-LZ4").canonical() == "bswap-interleaved-MBR-LZ4");
  REQUIRE(method_by_name("BSLBR-zlib").canonical() == "bswap-interleaved-BR-zlib");
  REQUIRE(method_by_name("BSLBR-LZ4").canonical() == "bswap-interleaved-BR-LZ4");
  const Method m = method_by_name("radixk4x4-none-LZ4");
  REQUIRE(m.codec == Codec::Lz4);
  REQUIRE(m.rect == RectMode::None);
  REQUIRE(m.schedule == "radixk4x4");
  REQUIRE(method_by_name("directsend-MBR-zlib").codec == Codec::Zlib);
  for (const Method& a : method_aliases())
    REQUIRE(method_by_name(a.canonical()).canonical() == a.canonical());
  REQUIRE(method_aliases().size() == all_methods().size() + 4);
  REQUIRE_THROWS_WITH(method_by_name("BSLMBR-gzip"), Contains("zlib or LZ4"));
  REQUIRE_THROWS_WITH(method_by_name("bswap-block-MBR-ZLIB"), Contains("zlib or LZ4"));
}

TEST_CASE("zlib and LZ4 give the raw method's final image bit for bit, every schedule",
          "[codec][methods]") {
  for (int n : {1, 2, 6, 8, 12}) {
    const int w = 61, h = 43;
    const auto scene = random_blob_scene(w, h, n, 900 + static_cast<std::uint64_t>(n));
    std::vector<std::string> schedules{"directsend", "23swap", "tree"};
    if (is_power_of_two(n)) {
      schedules.emplace_back("bswap-interleaved");
      schedules.emplace_back("bswap-block");
    }
    if (n == 6) schedules.emplace_back("radixk3x2");
    for (const std::string& s : schedules) {
      const auto made = make_schedule(s, {w, h, n, mixed()});
      const ImageLD exact = composite_reference_long_double(scene, made->front_to_back());
      const ErrorBound bound = over_depth_bound(made->over_depth(), n);
      for (const char* rect : {"none", "BR", "MBR"}) {
        const InProcessResult raw =
            run_schedule(method_by_name(fmt::format("{}-{}-raw", s, rect)), *made, scene);
        for (const char* codec : {"zlib", "LZ4"}) {
          const std::string name = fmt::format("{}-{}-{}", s, rect, codec);
          INFO(name << " n = " << n);
          const InProcessResult r = run_schedule(method_by_name(name), *made, scene);
          // lossless: the same pixels composited in the same order
          REQUIRE(r.final_image.pixels() == raw.final_image.pixels());
          REQUIRE(error_to_bound_ratio(r.final_image, exact, bound) <= 1.0);
          for (std::size_t p = 0; p < r.processors.size(); ++p)
            for (std::size_t k = 0; k < r.processors[p].stages.size(); ++k) {
              const StageRecord &c = r.processors[p].stages[k], &x = raw.processors[p].stages[k];
              // same footprints, same copies and overs; only the payload bytes differ
              REQUIRE(c.pixels_sent() == x.pixels_sent());
              REQUIRE(c.header_bytes_sent() == x.header_bytes_sent());
              REQUIRE(c.pack.copied == x.pack.copied);
              REQUIRE(c.absorb.composited == x.absorb.composited);
              REQUIRE(c.pack.bytes_produced == c.bytes_sent());
              const std::uint64_t in = 16 * c.pixels_sent(), out = 16 * c.absorb.composited;
              REQUIRE((codec[0] == 'z' ? c.pack.zlib_compressed : c.pack.lz4_compressed) == in);
              REQUIRE((codec[0] == 'z' ? c.pack.lz4_compressed : c.pack.zlib_compressed) == 0);
              REQUIRE((codec[0] == 'z' ? c.absorb.zlib_decompressed : c.absorb.lz4_decompressed) ==
                      out);
              REQUIRE(c.pack.zlib_decompressed + c.pack.lz4_decompressed == 0);
              REQUIRE(c.absorb.zlib_compressed + c.absorb.lz4_compressed == 0);
            }
        }
      }
    }
  }
}

TEST_CASE("a zlib or LZ4 message is the library's compressed size of the packed footprint",
          "[codec]") {
  // Blobs of a few flat colours, as a rendered subimage has: compressible beyond its blanks.
  const int w = 96, h = 80, n = 8;
  std::vector<Image> scene(n, Image(w, h));
  for (int i = 0; i < n; ++i)
    for (int y = 10 + 4 * i; y < 40 + 4 * i; ++y)
      for (int x = 5 + 7 * i; x < 45 + 7 * i; ++x)
        if ((x + y) % 5 != 0)
          scene[static_cast<std::size_t>(i)].at(x, y) = {0.1f, 0.2f, 0.05f, 0.5f};
  const OrderForTree order = mixed();
  const auto made = make_schedule("bswap-interleaved", {w, h, n, order});
  for (const char* rect : {"BR", "MBR"})
    for (Codec codec : {Codec::Zlib, Codec::Lz4}) {
      INFO(rect << " " << to_string(codec));
      const Method raw = method_by_name(fmt::format("bswap-interleaved-{}-raw", rect));
      const Method packed =
          method_by_name(fmt::format("bswap-interleaved-{}-{}", rect, to_string(codec)));
      std::uint64_t raw_bytes = 0, codec_bytes = 0;
      for (int r = 0; r < n; ++r) {
        // the same first round through both: the raw message holds the packed buffer
        ProcessorCompositor a(raw, *made, r, scene[static_cast<std::size_t>(r)]);
        ProcessorCompositor b(packed, *made, r, scene[static_cast<std::size_t>(r)]);
        REQUIRE(a.prepare() == b.prepare());
        WorkCounters ca, cb;
        const std::vector<Message> ma = a.pack(1, ca), mb = b.pack(1, cb);
        REQUIRE(ma.size() == 1);
        REQUIRE(mb.size() == 1);
        const std::uint64_t in = ma[0].raw.size() * sizeof(Pixel);
        REQUIRE(in == ma[0].payload_bytes);
        const std::uint64_t expected = in == 0 ? 0 : library_size(codec, ma[0].raw.data(), in);
        REQUIRE(mb[0].payload_bytes == expected);
        REQUIRE(mb[0].compressed.size() == expected);
        REQUIRE(mb[0].header_bytes == ma[0].header_bytes);
        REQUIRE(cb.bytes_produced == mb[0].header_bytes + expected);
        REQUIRE((codec == Codec::Zlib ? cb.zlib_compressed : cb.lz4_compressed) == in);
        REQUIRE(cb.copied == ca.copied);
        raw_bytes += in;
        codec_bytes += expected;
      }
      REQUIRE(raw_bytes > 0);
      REQUIRE(codec_bytes < raw_bytes / 2); // these buffers do compress
    }
}

TEST_CASE("a corrupt or truncated zlib / LZ4 block is refused, naming the codec",
          "[codec][bad-input]") {
  const int w = 32, h = 32, n = 2;
  const auto scene = random_blob_scene(w, h, n, 4);
  const auto made = make_schedule("bswap-interleaved", {w, h, n, rank_order()});
  for (const char* name : {"BSLMBR-zlib", "BSLMBR-LZ4"}) {
    INFO(name);
    const Method m = method_by_name(name);
    ProcessorCompositor p0(m, *made, 0, scene[0]), p1(m, *made, 1, scene[1]);
    p0.prepare();
    p1.prepare();
    WorkCounters c;
    std::vector<Message> from1 = p1.pack(1, c);
    REQUIRE(from1[0].compressed.size() > 8);
    const Image before = p0.image();
    Message cut = from1[0];
    cut.compressed.resize(cut.compressed.size() / 2);
    REQUIRE_THROWS_WITH(p0.absorb(1, {&cut}, c),
                        Contains(m.codec == Codec::Zlib ? "zlib" : "LZ4") &&
                            Contains("does not decompress"));
    REQUIRE(p0.image().pixels() == before.pixels());
    REQUIRE_THROWS_AS(decompress_bytes(Codec::Rle, nullptr, 0, nullptr, 0), std::invalid_argument);
  }
}

TEST_CASE("the cost model charges the codecs' per-byte costs on the side that does the work",
          "[codec][sim]") {
  sim::CostModel m;
  m.copy_per_pixel = 7e-9;
  m.over_per_pixel = 11e-9;
  m.zlib_compress_per_byte = 13e-9;
  m.zlib_decompress_per_byte = 17e-9;
  m.lz4_compress_per_byte = 19e-9;
  m.lz4_decompress_per_byte = 23e-9;
  WorkCounters pack;
  pack.copied = 1000;
  pack.zlib_compressed = 16000;
  pack.lz4_compressed = 3200;
  pack.zlib_decompressed = 99999; // receive-side counters are not send-side work
  WorkCounters absorb;
  absorb.composited = 500;
  absorb.zlib_decompressed = 8000;
  absorb.lz4_decompressed = 1600;
  absorb.zlib_compressed = 77777;
  // by hand: 1000 x 7 + 16000 x 13 + 3200 x 19 = 7000 + 208000 + 60800 ns
  REQUIRE(m.pack_seconds(pack) == Approx(275800e-9).epsilon(1e-12));
  // 500 x 11 + 8000 x 17 + 1600 x 23 = 5500 + 136000 + 36800 ns
  REQUIRE(m.absorb_seconds(absorb) == Approx(178300e-9).epsilon(1e-12));
  // the codecs' costs are not fitted: outside the fit's names, inside the file's
  // and each name reads its own field (the values set above, by name)
  const std::map<std::string, double> set_above = {{"zlib_compress_per_byte", 13e-9},
                                                   {"zlib_decompress_per_byte", 17e-9},
                                                   {"lz4_compress_per_byte", 19e-9},
                                                   {"lz4_decompress_per_byte", 23e-9}};
  const auto& fit = sim::cost_parameter_names();
  REQUIRE(sim::codec_cost_parameter_names().size() == set_above.size());
  for (const std::string& name : sim::codec_cost_parameter_names()) {
    REQUIRE(std::find(fit.begin(), fit.end(), name) == fit.end());
    REQUIRE(sim::cost_parameter(m, name) == set_above.at(name));
  }
  REQUIRE(sim::all_cost_parameter_names().size() == 10);
  REQUIRE(sim::cost_parameter(m, "lz4_decompress_per_byte") == 23e-9);
}

TEST_CASE(
    "calibration files carry the four codec costs, the shipped ones with their published source",
    "[codec][platform]") {
  const TempDir dir("codec-costs");
  std::string costs = "[costs]\n";
  double v = 1e-9;
  for (const std::string& name : sim::all_cost_parameter_names())
    costs += fmt::format("{} = {:.17g}\n", name, v += 1e-9);
  const sim::Calibration c = sim::load_calibration(dir.write("ok.toml", costs));
  REQUIRE(c.costs.zlib_compress_per_byte == Approx(8e-9));
  REQUIRE(c.costs.zlib_decompress_per_byte == Approx(9e-9));
  REQUIRE(c.costs.lz4_compress_per_byte == Approx(10e-9));
  REQUIRE(c.costs.lz4_decompress_per_byte == Approx(11e-9));
  std::string missing = costs.substr(0, costs.find("lz4_decompress_per_byte"));
  REQUIRE_THROWS_WITH(sim::load_calibration(dir.write("m.toml", missing)),
                      Contains("costs.lz4_decompress_per_byte: missing"));
  REQUIRE_THROWS_WITH(
      sim::load_calibration(dir.write("n.toml", costs + "zstd_compress_per_byte = 1e-9\n")),
      Contains("costs.zstd_compress_per_byte: unknown"));
  // the shipped calibration and its priors: the same codec costs, with their source (published
  // rates of the era, scaled to 1 GHz; the build machine's measured rates only bound them below)
  const std::string platforms = SORTLAST_SOURCE_DIR "/platforms/";
  sim::Calibration fitted = sim::load_calibration(platforms + "piii-1ghz.toml");
  sim::Calibration priors = sim::load_calibration(platforms + "piii-1ghz-priors.toml");
  for (const std::string& name : sim::codec_cost_parameter_names()) {
    INFO(name);
    REQUIRE(sim::cost_parameter(fitted.costs, name) > 0);
    REQUIRE(sim::cost_parameter(fitted.costs, name) == sim::cost_parameter(priors.costs, name));
  }
  REQUIRE_THAT(priors.codec_costs_source, Contains("LZO.TXT"));
  REQUIRE_THAT(priors.codec_costs_source, Contains("sortlast-bench"));
  REQUIRE(fitted.codec_costs_source == priors.codec_costs_source);
}

TEST_CASE("the work trace records the codec counters and refuses an older schema",
          "[codec][trace]") {
  const TempDir dir("codec-trace");
  app::CaseTrace t;
  t.key = "k";
  t.processors.resize(2);
  StageRecord s;
  s.sends.push_back({1, 40, 123, 77});
  s.receives.push_back({1, Depth::ReceivedInFront, false, 163});
  s.pack.copied = 77;
  s.pack.zlib_compressed = 1232;
  s.pack.lz4_compressed = 5;
  s.absorb.zlib_decompressed = 1234;
  s.absorb.lz4_decompressed = 6;
  s.absorb.composited = 3;
  t.processors[0].stages.push_back(s);
  s.pack.lz4_compressed = 99;
  t.processors[1].stages.push_back(s);
  const std::string path = dir.file("t.trace");
  app::write_trace(path, t);
  const app::CaseTrace u = app::read_trace(path);
  REQUIRE(u.processors.size() == 2);
  for (std::size_t p = 0; p < 2; ++p) {
    REQUIRE(u.processors[p].stages[0].pack == t.processors[p].stages[0].pack);
    REQUIRE(u.processors[p].stages[0].absorb == t.processors[p].stages[0].absorb);
  }
  REQUIRE(u.processors[1].stages[0].pack.lz4_compressed == 99);
  REQUIRE(u.processors[0].stages[0].absorb.zlib_decompressed == 1234);
  // the JSON export names every field
  REQUIRE(app::read_trace_document(path)["processors"][1]["rounds"][0]["pack"]["lz4_compressed"] ==
          99);
  // a file without the new fields (schema 2's counters under the new number) is malformed, and
  // the reader names the column it lacks
  nlohmann::json j = app::trace_body(u);
  REQUIRE(j["schema"] == app::kTraceSchema);
  REQUIRE(app::kTraceSchema >= 3);
  REQUIRE(app::trace_from_body(j, "same").processors[1].stages[0].pack.lz4_compressed == 99);
  nlohmann::json old = j;
  old["columns"]["counters"].erase(old["columns"]["counters"].size() - 1);
  REQUIRE_THROWS_WITH(app::trace_from_body(old, "old"), Contains("lz4_decompressed"));
  // columns in another order are another layout, refused rather than read shifted
  nlohmann::json swapped = j;
  std::swap(swapped["columns"]["send"][1], swapped["columns"]["send"][2]);
  REQUIRE_THROWS_WITH(app::trace_from_body(swapped, "swapped"), Contains("payload_bytes"));
  // a row shorter than its columns
  nlohmann::json short_row = j;
  short_row["processors"][0][2][0][2].erase(0);
  REQUIRE_THROWS_WITH(app::trace_from_body(short_row, "short"), Contains("counters record of"));
  j["schema"] = 2;
  REQUIRE_THROWS_WITH(app::trace_from_body(j, "v2"), Contains("schema 2"));
  // the text form of schema 4 (*.trace.json) is another layout, not read as this one
  std::ofstream(dir.file("v4.trace.json")) << R"({"checksum":"00000000","schema":4})";
  REQUIRE_THROWS_WITH(app::read_trace(dir.file("v4.trace.json")),
                      Contains("not a work trace this program reads"));
}

TEST_CASE("the codecs' what-if runs the Table 2 scene with the four MBR methods",
          "[codec][scenario-file]") {
  const app::Scenario w = app::load_scenario(SORTLAST_SOURCE_DIR "/scenarios/whatif-codecs.toml");
  const app::Scenario t = app::load_scenario(SORTLAST_SOURCE_DIR "/scenarios/table2.toml");
  REQUIRE(w.scene.volume == t.scene.volume);
  REQUIRE(w.scene.tf_preset == t.scene.tf_preset);
  REQUIRE(w.scene.width == t.scene.width);
  REQUIRE(w.scene.height == t.scene.height);
  REQUIRE(w.scene.sweep.views == t.scene.sweep.views);
  REQUIRE(w.scene.step == t.scene.step);
  REQUIRE(w.scene.zoom == t.scene.zoom);
  REQUIRE(w.scene.sweep.elevation_deg == t.scene.sweep.elevation_deg);
  REQUIRE(w.run.n == t.run.n);
  REQUIRE(w.run.methods ==
          std::vector<std::string>{"BSLMBR", "BSLMBRC", "BSLMBR-zlib", "BSLMBR-LZ4"});
}

TEST_CASE("a work trace with a byte changed or cut or added is refused as damaged",
          "[trace][cache]") {
  const TempDir dir("trace-damage");
  app::CaseTrace t;
  t.key = "k";
  t.processors.resize(2);
  t.processors[0].final_region = {0, 4};
  t.image_max_abs_error = 0.25;
  const std::string path = dir.file("t.trace");
  app::write_trace(path, t);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  REQUIRE(app::read_trace(path).image_max_abs_error == 0.25);
  // the body starts after three lines (magic, key, size and checksum): every one of its bytes
  // changed to another value is refused, most of them would still decode
  std::size_t at = 0;
  for (int line = 0; line < 3; ++line)
    at = bytes.find('\n', at) + 1;
  REQUIRE(at > 3);
  REQUIRE(bytes.size() > at + 20);
  for (std::size_t i = at; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);
    std::ofstream(dir.file("bad.trace"), std::ios::binary) << bad;
    INFO("byte " << i);
    REQUIRE_THROWS_WITH(app::read_trace(dir.file("bad.trace")), Contains("checksum mismatch"));
  }
  std::ofstream(dir.file("cut.trace"), std::ios::binary) << bytes.substr(0, bytes.size() - 3);
  REQUIRE_THROWS_WITH(app::read_trace(dir.file("cut.trace")), Contains("damaged work trace"));
  std::ofstream(dir.file("extra.trace"), std::ios::binary) << bytes << '\0';
  REQUIRE_THROWS_WITH(app::read_trace(dir.file("extra.trace")), Contains("damaged work trace"));
  // and the JSON export is the document the file holds
  CHECK(app::read_trace_document(path)["image_max_abs_error"] == 0.25);
}
