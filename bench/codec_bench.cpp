// Byte codecs on real packed buffers: zlib (levels 1 and 6) and LZ4 compress and decompress the
// MBR footprint of an image packed as the compositor packs it (16-byte float RGBA, blanks inside
// the spans included). Reports ns per uncompressed byte (ns_per_B: compressor input,
// decompressor output) and the compressed size as a fraction of it (ratio); pack_copy is the
// compositor's own segment copy of the same footprint, for comparison. Run with
// baseline/copy in the same invocation: platforms/piii-1ghz-priors.toml scales these rates to
// the Pentium III by the ratio of the copy baselines (see codec_costs_source there).
//
// Buffers: "belly-v3", the textured abdomen (at half the study's resolution per axis,
// 256 x 256 x 365, to keep the bench quick) through the ct-vessels-bone preset, rendered whole
// at 512 x 512: a rendered image's smooth colours; "blobs", one subimage of the random-blob
// scene (synthetic.hpp): random colours, the hardest case for a byte codec.
#include "compositing/bounding.hpp"
#include "compositing/codecs/codec.hpp"
#include "compositing/footprint.hpp"
#include "compositing/synthetic.hpp"
#include "scene/camera.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "scene/raycast.hpp"
#include "scene/transfer_function.hpp"

#include <benchmark/benchmark.h>
#include <cstring>
#include <map>
#include <memory>
#include <string>

namespace {
using namespace sortlast;

struct Packed {
  Image image;
  Footprint footprint;
  std::vector<Pixel> pixels; // the footprint packed
  std::size_t bytes() const { return pixels.size() * sizeof(Pixel); }
};

Image belly_v3_render() {
  const Volume volume = make_phantom("belly-v3", {256, 256, 365});
  const TransferFunction tf = transfer_function_preset("ct-vessels-bone");
  const SegmentedRayCaster caster(volume, tf, RenderSettings{});
  const Camera cam = orbit_camera(volume.bounds(), ViewSweep{12, 0.0f, 0.0f}, 0, 512, 512, 0.0f);
  return caster.render_whole(cam).to_dense();
}

const Packed& packed(const std::string& which) {
  static std::map<std::string, std::unique_ptr<Packed>> cache;
  auto& slot = cache[which];
  if (!slot) {
    slot = std::make_unique<Packed>();
    slot->image = which == "belly-v3" ? belly_v3_render() : random_blob_scene(512, 512, 1, 7)[0];
    const Region whole = Region::whole(512, 512);
    WorkCounters c;
    const RowSpans mbr = compute_mbr(slot->image, whole, c);
    slot->footprint = make_footprint(whole, RectMode::Multiple, hull(mbr, whole), mbr);
    for (const RowSegment& s : slot->footprint.segments)
      slot->pixels.insert(slot->pixels.end(), slot->image.row(s.y) + s.x0,
                          slot->image.row(s.y) + s.x1);
  }
  return *slot;
}

void per_byte(benchmark::State& state, std::size_t bytes) {
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  // inverted rate: CPU seconds per (1e-9 x bytes), i.e. ns per byte
  state.counters["ns_per_B"] =
      benchmark::Counter(1e-9 * double(bytes), benchmark::Counter::kIsIterationInvariantRate |
                                                   benchmark::Counter::kInvert);
}

void pack_copy(benchmark::State& state, const std::string& which) {
  const Packed& p = packed(which);
  std::vector<Pixel> out(p.pixels.size());
  for (auto _ : state) {
    Pixel* next = out.data();
    for (const RowSegment& s : p.footprint.segments) {
      std::memcpy(next, p.image.row(s.y) + s.x0, sizeof(Pixel) * std::size_t(s.width()));
      next += s.width();
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  per_byte(state, p.bytes());
}

void compress(benchmark::State& state, Codec codec, int level, const std::string& which) {
  const Packed& p = packed(which);
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    compress_bytes(codec, p.pixels.data(), p.bytes(), out, level);
    benchmark::DoNotOptimize(out.data());
  }
  per_byte(state, p.bytes());
  state.counters["ratio"] = double(out.size()) / double(p.bytes());
  state.counters["input_B"] = double(p.bytes());
}

void decompress(benchmark::State& state, Codec codec, int level, const std::string& which) {
  const Packed& p = packed(which);
  std::vector<std::uint8_t> stream;
  compress_bytes(codec, p.pixels.data(), p.bytes(), stream, level);
  std::vector<Pixel> out(p.pixels.size());
  for (auto _ : state) {
    decompress_bytes(codec, stream.data(), stream.size(), out.data(), p.bytes());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  if (std::memcmp(out.data(), p.pixels.data(), p.bytes()) != 0)
    state.SkipWithError("decompressed buffer differs from the input");
  per_byte(state, p.bytes());
}

// Registered at static initialisation, as BENCHMARK() does: codec/<buffer>/<what>.
[[maybe_unused]] const bool codec_benchmarks_registered = [] {
  for (const std::string which : {"belly-v3", "blobs"}) {
    const std::string tag = "codec/" + which + "/";
    benchmark::RegisterBenchmark((tag + "pack_copy").c_str(), pack_copy, which)
        ->Unit(benchmark::kMicrosecond);
    const struct {
      const char* name;
      Codec codec;
      int level;
    } codecs[] = {{"zlib1", Codec::Zlib, 1}, {"zlib6", Codec::Zlib, 6}, {"lz4", Codec::Lz4, 0}};
    for (const auto& c : codecs) {
      benchmark::RegisterBenchmark((tag + c.name + "_compress").c_str(), compress, c.codec, c.level,
                                   which)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark((tag + c.name + "_decompress").c_str(), decompress, c.codec,
                                   c.level, which)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  return true;
}();
} // namespace
