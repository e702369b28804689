#include "compositing/inprocess.hpp"

#include "compositing/schedules/registry.hpp"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <numeric>
#include <stdexcept>

namespace sortlast {

namespace {
template <class F> std::uint64_t sum(const std::vector<SendRecord>& v, F f) {
  std::uint64_t s = 0;
  for (const SendRecord& r : v)
    s += f(r);
  return s;
}
} // namespace

std::uint64_t StageRecord::header_bytes_sent() const {
  return sum(sends, [](const SendRecord& r) { return r.header_bytes; });
}
std::uint64_t StageRecord::payload_bytes_sent() const {
  return sum(sends, [](const SendRecord& r) { return r.payload_bytes; });
}
std::uint64_t StageRecord::pixels_sent() const {
  return sum(sends, [](const SendRecord& r) { return r.pixels; });
}
std::uint64_t StageRecord::bytes_received() const {
  std::uint64_t s = 0;
  for (const ReceiveRecord& r : receives)
    s += r.bytes;
  return s;
}

void record_sends(StageRecord& record, const Round& round, const std::vector<Message>& packed) {
  if (packed.size() != round.sends.size())
    throw std::logic_error(
        fmt::format("{} messages packed for {} sends", packed.size(), round.sends.size()));
  record.sends.clear();
  for (std::size_t m = 0; m < packed.size(); ++m)
    record.sends.push_back({round.sends[m].to, packed[m].header_bytes, packed[m].payload_bytes,
                            packed[m].footprint.pixels});
}

void record_receive(StageRecord& record, const Receive& receive, const Message& message) {
  record.receives.push_back({receive.from, receive.depth, receive.replaces, message.bytes()});
}

namespace {
// The method's schedule for these subimages' screen and count, then the run: the same for dense
// (Image) and sparse (SparseSubimage) subimages.
template <typename Subimages, typename... Memory>
InProcessResult run_with_order(const Method& method, Subimages subimages, const OrderForTree& order,
                               Memory... memory) {
  if (subimages.empty()) throw std::invalid_argument("run_in_process: no subimages");
  const auto schedule = make_schedule(method.schedule, {subimages[0].width(), subimages[0].height(),
                                                        static_cast<int>(subimages.size()), order});
  return run_schedule(method, *schedule, std::move(subimages), memory...);
}
} // namespace

InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const OrderForTree& order) {
  return run_with_order(method, std::move(subimages), order);
}

InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const VisibilityOrder& order) {
  return run_in_process(method, std::move(subimages),
                        [order](const CompositingTree&) { return order; });
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs every round over the processors' compositors. A processor packs just before it or a
// processor it sends to absorbs (its image is still the one it had when the round began), and a
// message is dropped once absorbed: binary swap at 4096^2 and n = 64 then holds a pair's
// messages at a time, not the whole round's (16 GiB of raw messages at stage 1).
InProcessResult run_compositors(const Schedule& schedule, std::vector<ProcessorCompositor> procs,
                                ScreenMemory memory = ScreenMemory::Lazy) {
  const int n = static_cast<int>(procs.size());
  const auto count = procs.size();
  InProcessResult result;
  result.processors.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (memory == ScreenMemory::Resident) procs[i].make_resident();
    result.processors[i].prepare = procs[i].prepare();
  }

  for (int k = 1; k <= schedule.rounds(); ++k) {
    std::vector<std::vector<Message>> outbox(count);
    std::vector<StageRecord> records(count);
    std::vector<bool> packed(count, false);
    auto ensure_packed = [&](std::size_t i) {
      if (packed[i]) return;
      const auto t0 = std::chrono::steady_clock::now();
      outbox[i] = procs[i].pack(k, records[i].pack);
      records[i].pack_wall_s = seconds_since(t0);
      record_sends(records[i], procs[i].round(k), outbox[i]);
      packed[i] = true;
    };
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      ensure_packed(i);
      const Round& rd = procs[i].round(k);
      std::vector<Message*> in;
      for (const Receive& rc : rd.receives) {
        const auto from = static_cast<std::size_t>(rc.from);
        ensure_packed(from);
        const std::vector<Send>& sends = procs[from].round(k).sends;
        const auto it =
            std::find_if(sends.begin(), sends.end(), [r](const Send& s) { return s.to == r; });
        if (it == sends.end())
          throw std::logic_error(fmt::format("schedule {}: round {}: {} expects a message from {}",
                                             schedule.name(), k, r, rc.from));
        Message& msg = outbox[from][static_cast<std::size_t>(it - sends.begin())];
        in.push_back(&msg);
        record_receive(records[i], rc, msg);
      }
      const std::vector<const Message*> received(in.begin(), in.end());
      const auto t0 = std::chrono::steady_clock::now();
      procs[i].absorb(k, received, records[i].absorb);
      records[i].absorb_wall_s = seconds_since(t0);
      for (Message* m : in) // each message has one receiver: its pixels are no longer needed
        *m = Message{};
      result.processors[i].stages.push_back(std::move(records[i]));
    }
  }
  for (std::size_t i = 0; i < count; ++i)
    result.processors[i].final_region = procs[i].owned();
  result.final_image = gather(procs);
  return result;
}

void check_count(const Schedule& schedule, std::size_t subimages) {
  if (static_cast<int>(subimages) != schedule.processors())
    throw std::invalid_argument(fmt::format("run_in_process: {} subimages for {} processors",
                                            subimages, schedule.processors()));
}
} // namespace

InProcessResult run_schedule(const Method& method, const Schedule& schedule,
                             std::vector<Image> subimages) {
  check_count(schedule, subimages.size());
  std::vector<ProcessorCompositor> procs;
  procs.reserve(subimages.size());
  for (std::size_t r = 0; r < subimages.size(); ++r)
    procs.emplace_back(method, schedule, static_cast<int>(r), std::move(subimages[r]));
  return run_compositors(schedule, std::move(procs));
}

InProcessResult run_schedule(const Method& method, const Schedule& schedule,
                             std::vector<SparseSubimage> subimages, ScreenMemory memory) {
  check_count(schedule, subimages.size());
  std::vector<ProcessorCompositor> procs;
  procs.reserve(subimages.size());
  for (std::size_t r = 0; r < subimages.size(); ++r) {
    procs.emplace_back(method, schedule, static_cast<int>(r), subimages[r]);
    subimages[r] = SparseSubimage(); // the compositor holds its own screen now
  }
  return run_compositors(schedule, std::move(procs), memory);
}

InProcessResult run_in_process(const Method& method, std::vector<SparseSubimage> subimages,
                               const VisibilityOrder& order, ScreenMemory memory) {
  return run_with_order(
      method, std::move(subimages), [order](const CompositingTree&) { return order; }, memory);
}

Image gather(const std::vector<ProcessorCompositor>& processors) {
  if (processors.empty()) throw std::invalid_argument("gather: no processors");
  const int w = processors[0].image().width(), h = processors[0].image().height();
  Image out(w, h);
  std::vector<int> owner(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  for (const ProcessorCompositor& p : processors) {
    const Region& r = p.owned();
    for (int j = 0; j < r.rows; ++j) {
      const int y = r.row_y(j);
      for (int x = r.x0; x < r.x1; ++x) {
        int& o = owner[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                       static_cast<std::size_t>(x)];
        if (o >= 0)
          throw std::logic_error(fmt::format("gather: pixel ({}, {}) owned by processors {} and {}",
                                             x, y, o, p.rank()));
        o = p.rank();
        out.at(x, y) = p.image().at(x, y);
      }
    }
  }
  for (std::size_t i = 0; i < owner.size(); ++i)
    if (owner[i] < 0)
      throw std::logic_error(fmt::format("gather: pixel ({}, {}) is owned by no processor",
                                         i % static_cast<std::size_t>(w),
                                         i / static_cast<std::size_t>(w)));
  return out;
}

} // namespace sortlast
