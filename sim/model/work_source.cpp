#include "sim/model/work_source.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::sim {

namespace {
StageRecord& record(ProcessorTrace& trace, int round) {
  if (trace.stages.size() < static_cast<std::size_t>(round))
    trace.stages.resize(static_cast<std::size_t>(round));
  return trace.stages[static_cast<std::size_t>(round - 1)];
}
} // namespace

PackedRound LiveWork::pack(int round) {
  PackedRound p;
  std::vector<Message> messages = c_.pack(round, p.counters);
  const Round& rd = c_.round(round);
  StageRecord& rec = record(trace_, round);
  record_sends(rec, rd, messages);
  rec.pack = p.counters;
  for (std::size_t m = 0; m < messages.size(); ++m) {
    PackedStage s;
    s.from = c_.rank();
    s.to = rd.sends[m].to;
    s.header_bytes = messages[m].header_bytes;
    s.payload_bytes = messages[m].payload_bytes;
    s.message = std::make_unique<const Message>(std::move(messages[m]));
    p.messages.push_back(std::move(s));
  }
  return p;
}

WorkCounters LiveWork::absorb(int round, const std::vector<const PackedStage*>& received) {
  std::vector<const Message*> in;
  StageRecord& rec = record(trace_, round);
  rec.receives.clear();
  const Round& rd = c_.round(round);
  for (std::size_t i = 0; i < received.size(); ++i) {
    in.push_back(received[i]->message.get());
    record_receive(rec, rd.receives.at(i), *received[i]->message);
  }
  WorkCounters c;
  c_.absorb(round, in, c);
  rec.absorb = c;
  trace_.final_region = c_.owned();
  return c;
}

PackedRound ReplayWork::pack(int round) {
  if (round < 1 || static_cast<std::size_t>(round) > trace_.stages.size())
    throw std::out_of_range(
        fmt::format("work trace has {} rounds, round {} asked", trace_.stages.size(), round));
  const StageRecord& rec = trace_.stages[static_cast<std::size_t>(round - 1)];
  PackedRound p;
  p.counters = rec.pack;
  for (const SendRecord& s : rec.sends) {
    PackedStage m;
    m.from = rank_;
    m.to = s.to;
    m.header_bytes = s.header_bytes;
    m.payload_bytes = s.payload_bytes;
    p.messages.push_back(std::move(m));
  }
  return p;
}

WorkCounters ReplayWork::absorb(int round, const std::vector<const PackedStage*>&) {
  return trace_.stages.at(static_cast<std::size_t>(round - 1)).absorb;
}

} // namespace sortlast::sim
