#pragma once
// One processor's side of a compositing schedule for one method: it owns a subimage and its
// bounding rectangle(s), packs what it sends in each round and absorbs what it receives. It
// knows nothing of how messages travel: the in-process driver, the SimGrid actors and any
// other transport call the same three operations, round by round.
#include "compositing/bounding.hpp"
#include "compositing/counters.hpp"
#include "compositing/image.hpp"
#include "compositing/message.hpp"
#include "compositing/method.hpp"
#include "compositing/schedule.hpp"
#include "compositing/sparse_image.hpp"

#include <vector>

namespace sortlast {

// Bump whenever a kernel's work counters or message sizes change for the same input: it is part
// of the work-trace cache key, so a kernel change never replays a stale trace.
constexpr int kKernelVersion = 3; // 3: zlib and LZ4 codecs and their four counters

class ProcessorCompositor {
public:
  // `subimage` must match the schedule's screen; it is validated (throws std::invalid_argument).
  // The schedule must outlive the compositor.
  ProcessorCompositor(const Method& method, const Schedule& schedule, int rank, Image subimage);
  // From a sparse subimage: validates only its stored pixels, so the screen's untouched pages
  // are never read (reading maps them, a page fault each).
  ProcessorCompositor(const Method& method, const Schedule& schedule, int rank,
                      const SparseSubimage& subimage);

  // Builds the BR or MBR of the whole subimage (O(A)); nothing for RectMode::None.
  WorkCounters prepare();
  // Makes the whole screen's memory resident (pixel_buffer.hpp), as a renderer's framebuffer
  // is, so that compositing into pixels this subimage left blank does not take a page fault a
  // page: what a timed run does before its clock starts (sortlast-mpi, calibrate-host). The
  // simulator's own runs keep the lazy screen: they are charged by counters, not timed.
  void make_resident() { image_.pixels().make_resident(); }
  // Packs every message of round k, in the round's send order; the counters are the send-side
  // (copy) work.
  std::vector<Message> pack(int k, WorkCounters& counters);
  // Composites the round's messages, given in the round's receive order, into the kept region,
  // then updates the BR/MBR and gives up what it sent; the counters are the receive-side
  // (calculation) work. Throws on a message that does not fit its receive.
  void absorb(int k, const std::vector<const Message*>& received, WorkCounters& counters);

  int rank() const { return rank_; }
  const Region& owned() const { return owned_; }
  const Image& image() const { return image_; }
  const Rect& br() const { return br_; }
  const RowSpans& mbr() const { return mbr_; }
  const Method& method() const { return method_; }
  const Round& round(int k); // the schedule's round k for this processor (cached)

private:
  struct Validated {};
  ProcessorCompositor(const Method& method, const Schedule& schedule, int rank, Image subimage,
                      Validated);
  Message pack_one(const Region& region, WorkCounters& counters) const;
  void update_rectangles(const Region& kept, const std::vector<const Message*>& received,
                         WorkCounters& counters);

  Method method_;
  const Schedule& schedule_;
  int rank_;
  Image image_;
  // Rows that may hold written pixels (the subimage's, then received ones): what
  // discard_outside needs to skip gaps with nothing resident.
  std::vector<std::uint8_t> written_rows_;
  Region owned_;
  Rect br_;
  RowSpans mbr_;
  int round_k_ = 0;
  Round round_;
  // from a sparse subimage: prepare()'s MBR and counters, found without reading the screen
  bool prescanned_ = false;
  RowSpans prescan_mbr_;
  WorkCounters prescan_counters_;
};

} // namespace sortlast
