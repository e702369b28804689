#pragma once
// The work trace of one case (scene, view, n, method): per processor and round the kernels'
// counters and every message's size, all as named fields, plus what the live run measured on the
// pixels. On disk it is CBOR (nlohmann's binary JSON: the same document, 21 % smaller and parsed
// 1.2 x faster than its text, 2.6 against 3.1 ms for a 64-processor trace: building the document
// is most of a read) in a checked file (size and CRC-32); `sortlast trace FILE` prints it as JSON.
// A case that differs only in platform, network model or costs replays it without touching a pixel.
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
// field, so a damaged cache entry is recorded again instead of replayed; 5 is the same document as
// CBOR in a checked file, *.trace instead of *.trace.json). Part of the cache key: a layout change
// never reads an old file.
constexpr int kTraceSchema = 5;

struct CaseTrace {
  std::string key; // what the trace was recorded for
  std::vector<ProcessorTrace> processors;
  double image_max_abs_error = 0; // gathered image vs double-precision serial reference
  std::uint64_t nonblank_final = 0;
  double nonblank_p0_mean = 0;
};

void write_trace(const std::string& path, const CaseTrace& trace);
// Throws std::runtime_error naming the file on a missing, damaged, other-version or malformed one.
CaseTrace read_trace(const std::string& path);

// True when the file is a whole trace of this layout (its size and CRC-32 check out): what
// a run asks before it decides a view needs no rendering. Reads the file, parses nothing.
bool trace_file_intact(const std::string& path);

// The document a trace file holds (what `sortlast trace` prints), and back.
nlohmann::json trace_document(const CaseTrace& trace);
nlohmann::json read_trace_document(const std::string& path);
CaseTrace trace_from_document(const nlohmann::json& document, const std::string& path);

} // namespace sortlast::app
