// The receive path from hostile bytes: a message header (decode_header), its payload
// (decode_payload: raw pixels, the RLE stream, a zlib or LZ4 block) and the absorb that
// composites it (RLE: decode-and-composite in one pass). Input: byte 0 picks the method, bytes 1-2
// (little-endian) the header's length, then the header, then the payload.
// Every rejection must be an exception; anything else ASan/UBSan see is a bug.
#include "compositing/compositor.hpp"
#include "compositing/message.hpp"
#include "compositing/method.hpp"
#include "compositing/schedules/registry.hpp"
#include "compositing/synthetic.hpp"
#include "compositing/wire.hpp"

#include <cstdint>
#include <exception>
#include <memory>
#include <vector>

using namespace sortlast;

namespace {
constexpr int kWidth = 16, kHeight = 8, kN = 2;

struct Setup {
  Method method;
  std::unique_ptr<Schedule> schedule;
  Image local{kWidth, kHeight};
};

const std::vector<Setup>& setups() {
  static const std::vector<Setup> all = [] {
    std::vector<Setup> s;
    for (const char* name : {"BS", "BSBRC", "BSLBR", "BSLBRC", "BSLMBR", "BSLMBRC", "BSLBR-zlib",
                             "BSLMBR-LZ4", "23swap-MBR-RLE", "radixk2-none-zlib"}) {
      Setup x;
      x.method = method_by_name(name);
      x.schedule = make_schedule(x.method.schedule, {kWidth, kHeight, kN, rank_order()});
      x.local = random_sparse(kWidth, kHeight, 0.5, 7);
      s.push_back(std::move(x));
    }
    return s;
  }();
  return all;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return 0;
  const Setup& s = setups()[data[0] % setups().size()];
  const std::size_t header = std::min<std::size_t>(data[1] | (std::size_t(data[2]) << 8), size - 3);
  const std::uint8_t* h = data + 3;
  const std::uint8_t* p = h + header;
  const std::size_t payload = size - 3 - header;
  try {
    ProcessorCompositor rank0(s.method, *s.schedule, 0, s.local);
    rank0.prepare();
    const Receive& rc = rank0.round(1).receives.at(0);
    Message m = decode_header(h, header, rc.region, s.method);
    decode_payload(p, payload, s.method, m);
    WorkCounters c;
    rank0.absorb(1, {&m}, c);
  } catch (const std::exception&) {
    // refused with a reason: what a reader must do with bad bytes
  }
  return 0;
}
