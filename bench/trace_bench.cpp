// Reading a work trace (tools/study/trace_io.hpp), the part of a replayed case that is not the
// engine: a binary-swap trace of the Table 2 shape (64 processors, 6 rounds, one send and one
// receive a round) from the kernels on the random-blob scene, written to a checked file once
// and read back per iteration (file, checksum, CBOR document, records). Reports the file's size
// (bytes) beside the time; the same document with named fields, as `sortlast trace` prints it,
// is parsed from CBOR for comparison (trace_document_cbor: what schema 5 stored).
#include "compositing/inprocess.hpp"
#include "compositing/method.hpp"
#include "compositing/synthetic.hpp"
#include "tools/study/trace_io.hpp"

#include <benchmark/benchmark.h>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

namespace {
using namespace sortlast;

const app::CaseTrace& table2_shape_trace() {
  static const app::CaseTrace trace = [] {
    app::CaseTrace t;
    t.key = "bench";
    const Method m = method_by_name("BSLMBRC");
    t.processors = run_in_process(m, random_blob_scene(256, 256, 64, 3), rank_order()).processors;
    return t;
  }();
  return trace;
}

const std::string& trace_path() {
  static const std::string path = [] {
    std::string p =
        (std::filesystem::temp_directory_path() / fmt::format("trace-bench-{}.trace", ::getpid()))
            .string();
    app::write_trace(p, table2_shape_trace());
    return p;
  }();
  return path;
}

void BM_read_trace(benchmark::State& state) {
  const std::string& path = trace_path();
  for (auto _ : state) {
    app::CaseTrace t = app::read_trace(path);
    benchmark::DoNotOptimize(t.processors.data());
  }
  state.counters["bytes"] = double(std::filesystem::file_size(path));
  state.counters["processors"] = double(table2_shape_trace().processors.size());
}
BENCHMARK(BM_read_trace)->Unit(benchmark::kMillisecond);

void BM_trace_document_cbor(benchmark::State& state) {
  const std::vector<std::uint8_t> cbor =
      nlohmann::json::to_cbor(app::trace_document(table2_shape_trace()));
  for (auto _ : state) {
    nlohmann::json j = nlohmann::json::from_cbor(cbor);
    benchmark::DoNotOptimize(j.size());
  }
  state.counters["bytes"] = double(cbor.size());
}
BENCHMARK(BM_trace_document_cbor)->Unit(benchmark::kMillisecond);

} // namespace
