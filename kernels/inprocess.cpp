#include "inprocess.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

InProcessResult run_in_process(const Method& method, std::vector<Image> subimages,
                               const VisibilityOrder& order) {
  if (subimages.empty()) throw std::invalid_argument("run_in_process: no subimages");
  const int n = static_cast<int>(subimages.size());
  const BinarySwapSchedule schedule(method.splitting, subimages[0].width(), subimages[0].height(),
                                    n, order);
  std::vector<ProcessorCompositor> procs;
  procs.reserve(subimages.size());
  for (int r = 0; r < n; ++r)
    procs.emplace_back(method, schedule, r, std::move(subimages[static_cast<std::size_t>(r)]));

  InProcessResult result;
  result.processors.resize(subimages.size());
  for (int r = 0; r < n; ++r)
    result.processors[static_cast<std::size_t>(r)].prepare =
        procs[static_cast<std::size_t>(r)].prepare();

  for (int k = 1; k <= schedule.stages(); ++k) {
    std::vector<Message> outbox(subimages.size());
    std::vector<StageRecord> records(subimages.size());
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      StageRecord& rec = records[i];
      const StageStep st = schedule.step(r, k);
      rec.partner = st.partner;
      rec.partner_depth = st.partner_depth;
      outbox[i] = procs[i].pack(k, rec.pack);
      rec.header_bytes_sent = outbox[i].header_bytes;
      rec.payload_bytes_sent = outbox[i].payload_bytes;
      rec.pixels_sent = outbox[i].footprint.pixels;
    }
    for (int r = 0; r < n; ++r) {
      const auto i = static_cast<std::size_t>(r);
      const Message& in = outbox[static_cast<std::size_t>(records[i].partner)];
      records[i].bytes_received = in.bytes();
      procs[i].absorb(k, in, records[i].absorb);
      result.processors[i].stages.push_back(records[i]);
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
