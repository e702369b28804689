#include "inprocess.hpp"

#include "schedules/registry.hpp"

#include <algorithm>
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

InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const OrderForTree& order) {
  if (subimages.empty()) throw std::invalid_argument("run_in_process: no subimages");
  const auto schedule = make_schedule(method.schedule, {subimages[0].width(), subimages[0].height(),
                                                        static_cast<int>(subimages.size()), order});
  return run_schedule(method, *schedule, std::move(subimages));
}

InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const VisibilityOrder& order) {
  return run_in_process(method, std::move(subimages),
                        [order](const CompositingTree&) { return order; });
}

InProcessResult run_schedule(const Method& method, const Schedule& schedule,
                             std::vector<Image> subimages) {
  const int n = static_cast<int>(subimages.size());
  if (n != schedule.processors())
    throw std::invalid_argument(
        fmt::format("run_in_process: {} subimages for {} processors", n, schedule.processors()));
  std::vector<ProcessorCompositor> procs;
  procs.reserve(subimages.size());
  for (int r = 0; r < n; ++r)
    procs.emplace_back(method, schedule, r, std::move(subimages[static_cast<std::size_t>(r)]));

  InProcessResult result;
  result.processors.resize(subimages.size());
  for (int r = 0; r < n; ++r)
    result.processors[static_cast<std::size_t>(r)].prepare =
        procs[static_cast<std::size_t>(r)].prepare();

  for (int k = 1; k <= schedule.rounds(); ++k) {
    std::vector<std::vector<Message>> outbox(subimages.size());
    std::vector<StageRecord> records(subimages.size());
    // inbox[r]: (sender, index in the sender's outbox), senders ascending
    std::vector<std::vector<std::pair<int, std::size_t>>> inbox(subimages.size());
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      outbox[i] = procs[i].pack(k, records[i].pack);
      const Round& rd = procs[i].round(k);
      record_sends(records[i], rd, outbox[i]);
      for (std::size_t m = 0; m < outbox[i].size(); ++m)
        inbox[static_cast<std::size_t>(rd.sends[m].to)].emplace_back(r, m);
    }
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      const Round& rd = procs[i].round(k);
      std::vector<const Message*> in;
      for (const Receive& rc : rd.receives) {
        const auto it = std::lower_bound(inbox[i].begin(), inbox[i].end(),
                                         std::pair<int, std::size_t>{rc.from, 0});
        if (it == inbox[i].end() || it->first != rc.from)
          throw std::logic_error(fmt::format("schedule {}: round {}: {} expects a message from {}",
                                             schedule.name(), k, r, rc.from));
        const Message& msg = outbox[static_cast<std::size_t>(rc.from)][it->second];
        in.push_back(&msg);
        record_receive(records[i], rc, msg);
      }
      procs[i].absorb(k, in, records[i].absorb);
      result.processors[i].stages.push_back(std::move(records[i]));
    }
  }
  for (int r = 0; r < n; ++r)
    result.processors[static_cast<std::size_t>(r)].final_region =
        procs[static_cast<std::size_t>(r)].owned();
  result.final_image = gather(procs);
  return result;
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
