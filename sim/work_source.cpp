#include "work_source.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

PackedStage LiveWork::pack(int stage) {
  PackedStage p;
  auto m = std::make_shared<Message>(c_.pack(stage, p.counters));
  p.header_bytes = m->header_bytes;
  p.payload_bytes = m->payload_bytes;
  p.message = std::move(m);
  if (trace_.stages.size() < static_cast<std::size_t>(stage))
    trace_.stages.resize(static_cast<std::size_t>(stage));
  StageRecord& rec = trace_.stages[static_cast<std::size_t>(stage - 1)];
  rec.header_bytes_sent = p.header_bytes;
  rec.payload_bytes_sent = p.payload_bytes;
  rec.pixels_sent = p.message->footprint.pixels;
  rec.pack = p.counters;
  return p;
}

WorkCounters LiveWork::absorb(int stage, const PackedStage& received) {
  WorkCounters c;
  c_.absorb(stage, *received.message, c);
  StageRecord& rec = trace_.stages.at(static_cast<std::size_t>(stage - 1));
  rec.bytes_received = received.header_bytes + received.payload_bytes;
  rec.absorb = c;
  trace_.final_region = c_.owned();
  return c;
}

PackedStage ReplayWork::pack(int stage) {
  if (stage < 1 || static_cast<std::size_t>(stage) > trace_.stages.size())
    throw std::out_of_range(
        fmt::format("work trace has {} stages, stage {} asked", trace_.stages.size(), stage));
  const StageRecord& rec = trace_.stages[static_cast<std::size_t>(stage - 1)];
  PackedStage p;
  p.header_bytes = rec.header_bytes_sent;
  p.payload_bytes = rec.payload_bytes_sent;
  p.counters = rec.pack;
  return p;
}

WorkCounters ReplayWork::absorb(int stage, const PackedStage&) {
  return trace_.stages.at(static_cast<std::size_t>(stage - 1)).absorb;
}

} // namespace sortlast::sim
