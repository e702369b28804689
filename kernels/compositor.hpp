#pragma once
// One processor's side of binary-swap compositing for one method: it owns a subimage and its
// bounding rectangle(s), packs what it sends at each stage and absorbs what it receives. It
// knows nothing of how messages travel: the in-process driver, the SimGrid actors and any
// other transport call the same three operations.
#include "bounding.hpp"
#include "counters.hpp"
#include "image.hpp"
#include "message.hpp"
#include "method.hpp"
#include "schedule.hpp"

namespace sortlast {

// Bump whenever a kernel's work counters or message sizes change for the same input: it is part
// of the work-trace cache key, so a kernel change never replays a stale trace.
constexpr int kKernelVersion = 1;

class ProcessorCompositor {
public:
  // `subimage` must match the schedule's screen; it is validated (throws std::invalid_argument).
  // The schedule must outlive the compositor.
  ProcessorCompositor(const Method& method, const BinarySwapSchedule& schedule, int rank,
                      Image subimage);

  // Builds the BR or MBR of the whole subimage (O(A)); nothing for RectMode::None.
  WorkCounters prepare();
  // Packs the region sent at `stage`; the counters are the send-side (copy) work.
  Message pack(int stage, WorkCounters& counters) const;
  // Composites the partner's message into the kept region and updates the BR/MBR; the counters
  // are the receive-side (calculation) work. Throws on a message that does not fit the stage.
  void absorb(int stage, const Message& message, WorkCounters& counters);

  int rank() const { return rank_; }
  const Region& owned() const { return owned_; }
  const Image& image() const { return image_; }
  const Rect& br() const { return br_; }
  const RowSpans& mbr() const { return mbr_; }
  const Method& method() const { return method_; }

private:
  void update_rectangles(const Region& kept, const Footprint& received, WorkCounters& counters);

  Method method_;
  const BinarySwapSchedule& schedule_;
  int rank_;
  Image image_;
  Region owned_;
  Rect br_;
  RowSpans mbr_;
};

} // namespace sortlast
