#pragma once
// Runs a method's binary-swap schedule for n processors inside one process: every exchange is a
// direct hand-over of the Message. It returns the gathered final image and, per processor and
// stage, the work counters and message sizes: the work trace a simulator charges time for.
#include "compositor.hpp"

#include <vector>

namespace sortlast {

struct StageRecord {
  int partner = 0;
  Depth partner_depth = Depth::ReceivedBehind;
  std::uint64_t header_bytes_sent = 0;
  std::uint64_t payload_bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t pixels_sent = 0; // footprint pixels (before RLE)
  WorkCounters pack;             // send side: copy, RLE encode      (the study's T_cpy)
  WorkCounters absorb;           // receive side: decode, over, BR/MBR update (T_cal)
  std::uint64_t bytes_sent() const { return header_bytes_sent + payload_bytes_sent; }
};

struct ProcessorTrace {
  WorkCounters prepare; // initial BR/MBR over the whole subimage
  std::vector<StageRecord> stages;
  Region final_region;
};

struct InProcessResult {
  std::vector<ProcessorTrace> processors;
  Image final_image;
};

// Throws std::invalid_argument for n not a power of two, mismatched sizes or invalid pixels.
InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const VisibilityOrder& order);

// Assembles the final image from each processor's owned region; throws if the regions do not
// tile the screen exactly once.
Image gather(const std::vector<ProcessorCompositor>& processors);

} // namespace sortlast
