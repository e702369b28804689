#pragma once
// The work trace of one case (scene, view, n, method): per processor and round the kernels'
// counters and every message's size, plus what the live run measured on the pixels. On disk it
// is CBOR (nlohmann's binary JSON) in a checked file (size and CRC-32): every record an array of
// numbers, in the order of the column names the file carries, so reading builds no keyed object
// per record. A 64-processor binary-swap trace is 23 KB and reads in 0.84 ms (file, checksum,
// document, records), where schema 5's named document was 184 KB and took 2.4 ms to parse alone
// (`sortlast-bench --benchmark_filter=trace`). `sortlast trace FILE` prints it with named
// fields, as JSON. A case that differs only in platform, network model or costs replays it
// without touching a pixel.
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

// Version of the trace file's layout (schema 1 had positional arrays and one partner per
// stage; 2 named fields; 3 adds the byte codecs' counters zlib_compressed, zlib_decompressed,
// lz4_compressed, lz4_decompressed; 4 adds "checksum", the CRC-32 of the file's bytes after that
// field, so a damaged cache entry is recorded again instead of replayed; 5 is the same document as
// CBOR in a checked file, *.trace instead of *.trace.json; 6 stores records as rows of numbers
// under the file's column names). Part of the cache key: a layout change never reads an old file.
constexpr int kTraceSchema = 6;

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

// The trace with named fields (what `sortlast trace` prints), and the file's own.
nlohmann::json trace_document(const CaseTrace& trace);
nlohmann::json read_trace_document(const std::string& path);
// The file's body: its columns and rows (schema 6), and back; a body of another schema, or
// lacking a column, throws std::runtime_error naming `path` and what was expected.
nlohmann::json trace_body(const CaseTrace& trace);
CaseTrace trace_from_body(const nlohmann::json& body, const std::string& path);

} // namespace sortlast::app
