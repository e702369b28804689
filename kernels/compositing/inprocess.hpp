#pragma once
// Runs a method's schedule for n processors inside one process: every exchange is a direct
// hand-over of the Message. It returns the gathered final image and, per processor and round,
// the work counters and message sizes: the work trace a simulator charges time for.
#include "compositing/compositor.hpp"

#include <vector>

namespace sortlast {

struct SendRecord {
  int to = 0;
  std::uint64_t header_bytes = 0;
  std::uint64_t payload_bytes = 0;
  std::uint64_t pixels = 0; // footprint pixels (before RLE)
  std::uint64_t bytes() const { return header_bytes + payload_bytes; }
};
struct ReceiveRecord {
  int from = 0;
  Depth depth = Depth::ReceivedBehind;
  bool replaces = false;
  std::uint64_t bytes = 0;
};

// One processor's round (binary swap: a stage, one send and one receive).
struct StageRecord {
  std::vector<SendRecord> sends;       // the schedule's send order
  std::vector<ReceiveRecord> receives; // the schedule's compositing order
  WorkCounters pack;                   // send side: copy, RLE encode      (the study's T_cpy)
  WorkCounters absorb;                 // receive side: decode, over, BR/MBR update (T_cal)
  // wall seconds of this machine's pack and absorb (the in-process driver only; never part of a
  // trace, which holds the counters a cost model charges): what `calibrate-host` fits
  double pack_wall_s = 0, absorb_wall_s = 0;

  std::uint64_t header_bytes_sent() const;
  std::uint64_t payload_bytes_sent() const;
  std::uint64_t bytes_sent() const { return header_bytes_sent() + payload_bytes_sent(); }
  std::uint64_t pixels_sent() const;
  std::uint64_t bytes_received() const;
};

// The one place a round's record is filled (the in-process driver and the SimGrid actors' live
// work both call these): what the compositor packed, in the round's send order, and each
// message it absorbed, in the round's receive order.
void record_sends(StageRecord& record, const Round& round, const std::vector<Message>& packed);
void record_receive(StageRecord& record, const Receive& receive, const Message& message);

struct ProcessorTrace {
  WorkCounters prepare; // initial BR/MBR over the whole subimage
  std::vector<StageRecord> stages;
  Region final_region;
};

struct InProcessResult {
  std::vector<ProcessorTrace> processors;
  Image final_image;
};

// `memory`: ScreenMemory::Resident makes every processor's screen resident before the first
// round (ProcessorCompositor::make_resident: n screens of memory), for timing the kernels.
enum class ScreenMemory { Lazy, Resident };
// Runs the method's schedule (made from the registry for n = subimages.size(), the screen of
// the subimages and the view's order). Throws std::invalid_argument for an n the schedule does
// not allow, mismatched sizes or invalid pixels.
InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const OrderForTree& order);
// The same with one order for the schedule's tree (it must have enough levels).
InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const VisibilityOrder& order);
InProcessResult run_schedule(const Method& method, const Schedule& schedule,
                             std::vector<Image> subimages);
// From sparse subimages (the renderer's form): only their stored pixels are validated and
// written, so memory follows the pixels, not n screens; same results and work as from the dense
// subimages.
InProcessResult run_schedule(const Method& method, const Schedule& schedule,
                             std::vector<SparseSubimage> subimages,
                             ScreenMemory memory = ScreenMemory::Lazy);
InProcessResult run_in_process(const Method& method, std::vector<SparseSubimage> subimages,
                               const VisibilityOrder& order,
                               ScreenMemory memory = ScreenMemory::Lazy);

// Assembles the final image from each processor's owned region; throws if the regions do not
// tile the screen exactly once.
Image gather(const std::vector<ProcessorCompositor>& processors);

} // namespace sortlast
