#pragma once
// The work trace of one case (scene, view, n, method) as JSON: per processor and round the
// kernels' counters and every message's size, all as named fields, plus what the live run measured
// on the pixels. A case that differs only in platform, network model or costs replays it without
// touching a pixel.
#include "compositing/inprocess.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace sortlast {
// One processor's trace as the file holds it (the MPI backend gathers them this way).
void to_json(nlohmann::json& j, const ProcessorTrace& p);
void from_json(const nlohmann::json& j, ProcessorTrace& p);
} // namespace sortlast

namespace sortlast::app {

// Version of the trace file's layout (named fields; schema 1 had positional arrays and one
// partner per stage; 3 adds the byte codecs' counters zlib_compressed, zlib_decompressed,
// lz4_compressed, lz4_decompressed; 4 adds "checksum", the CRC-32 of the file's bytes after that
// field, so a damaged cache entry is recorded again instead of replayed). Part of the cache key: a
// layout change never reads an old file.
constexpr int kTraceSchema = 4;

struct CaseTrace {
  std::string key; // what the trace was recorded for
  std::vector<ProcessorTrace> processors;
  double image_max_abs_error = 0; // gathered image vs double-precision serial reference
  std::uint64_t nonblank_final = 0;
  double nonblank_p0_mean = 0;
};

void write_trace(const std::string& path, const CaseTrace& trace);
// Throws std::runtime_error on a malformed file.
CaseTrace read_trace(const std::string& path);

} // namespace sortlast::app
