// Writes the wire target's seed corpus: for each of its methods, the real first-round message of
// rank 1 to rank 0 (header and payload, as fuzz_wire.cpp reads them), so fuzzing starts from
// inputs that get through decode_header, decode_payload and absorb.
//   make-wire-seeds DIR
#include "compositing/compositor.hpp"
#include "compositing/method.hpp"
#include "compositing/schedules/registry.hpp"
#include "compositing/synthetic.hpp"
#include "compositing/wire.hpp"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using namespace sortlast;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make-wire-seeds DIR\n");
    return 2;
  }
  // the same list, in the same order, as fuzz_wire.cpp
  const char* names[] = {
      "BS",      "BSBRC",      "BSLBR",      "BSLBRC",         "BSLMBR",
      "BSLMBRC", "BSLBR-zlib", "BSLMBR-LZ4", "23swap-MBR-RLE", "radixk2-none-zlib"};
  for (std::size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
    const Method m = method_by_name(names[i]);
    const auto schedule = make_schedule(m.schedule, {16, 8, 2, rank_order()});
    ProcessorCompositor rank1(m, *schedule, 1, random_sparse(16, 8, 0.5, 11));
    rank1.prepare();
    WorkCounters c;
    const std::vector<Message> sent = rank1.pack(1, c);
    const Region& region = rank1.round(1).sends.at(0).region;
    const std::vector<std::uint8_t> header = encode_header(sent.at(0), region, m);
    std::vector<std::uint8_t> scratch;
    const PayloadView payload = payload_bytes(sent.at(0), m, scratch);
    std::ofstream out(std::string(argv[1]) + "/" + names[i], std::ios::binary);
    const char prefix[3] = {char(i), char(header.size() & 0xff), char(header.size() >> 8)};
    out.write(prefix, 3);
    out.write(reinterpret_cast<const char*>(header.data()), std::streamsize(header.size()));
    out.write(reinterpret_cast<const char*>(payload.bytes), std::streamsize(payload.size));
  }
  return 0;
}
