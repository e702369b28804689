#include "tools/study/chrome_trace.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::app {

namespace {
constexpr int kPid = 1;     // one process: the simulated machine
constexpr double kUs = 1e6; // the format's unit: microseconds
const char* const kCategory = "sortlast";

nlohmann::json metadata(const char* name, int tid, const nlohmann::json& args) {
  nlohmann::json e{{"name", name}, {"ph", "M"}, {"pid", kPid}, {"args", args}};
  if (tid >= 0) e["tid"] = tid;
  return e;
}

// Where a processor's round moves data: the start of its last transfer (the data phase, or the
// headers when nothing follows them) as a sender, its end as a receiver; the round's own ends
// when it has no transfer.
struct Transfer {
  double begin, end;
};
Transfer round_transfer(const sim::StageTiming& s) {
  Transfer t{s.start, s.start};
  if (!s.intervals.empty()) t = {s.intervals.back().end, s.intervals.back().end};
  for (const sim::Interval& i : s.intervals)
    if (i.phase == sim::Phase::Transfer) t = {i.begin, i.end};
  return t;
}
} // namespace

nlohmann::json chrome_trace(const std::vector<sim::ActorTimeline>& timelines,
                            const Schedule& schedule, const std::string& title,
                            const nlohmann::json& about) {
  const int n = static_cast<int>(timelines.size());
  if (n != schedule.processors())
    throw std::invalid_argument(
        fmt::format("chrome trace: {} timelines for a schedule of {}", n, schedule.processors()));
  double t_all = 0;
  for (const sim::ActorTimeline& a : timelines)
    t_all = std::max(t_all, a.end);
  nlohmann::json events = nlohmann::json::array();
  events.push_back(metadata("process_name", -1, {{"name", title}}));
  for (int r = 0; r < n; ++r) {
    events.push_back(metadata("thread_name", r, {{"name", fmt::format("processor {}", r)}}));
    events.push_back(metadata("thread_sort_index", r, {{"sort_index", r}}));
  }
  for (int r = 0; r < n; ++r) {
    const sim::ActorTimeline& a = timelines[static_cast<std::size_t>(r)];
    for (std::size_t k = 0; k < a.stages.size(); ++k)
      for (const sim::Interval& i : a.stages[k].intervals)
        events.push_back({{"name", sim::to_string(i.phase)},
                          {"cat", kCategory},
                          {"ph", "X"},
                          {"pid", kPid},
                          {"tid", r},
                          {"ts", i.begin * kUs},
                          {"dur", (i.end - i.begin) * kUs},
                          {"args", {{"round", k + 1}}}});
    events.push_back({{"name", "finish"},
                      {"cat", kCategory},
                      {"ph", "X"},
                      {"pid", kPid},
                      {"tid", r},
                      {"ts", a.end * kUs},
                      {"dur", (t_all - a.end) * kUs},
                      {"args", nlohmann::json::object()}});
  }
  // one flow a message: its id numbers the schedule's sends, round by round
  std::uint64_t id = 0;
  for (int k = 1; k <= schedule.rounds(); ++k)
    for (int r = 0; r < n; ++r) {
      const auto& stages = timelines[static_cast<std::size_t>(r)].stages;
      if (static_cast<int>(stages.size()) < k) continue;
      for (const Send& send : schedule.round(r, k).sends) {
        const auto& to = timelines.at(static_cast<std::size_t>(send.to)).stages;
        if (static_cast<int>(to.size()) < k) continue;
        const Transfer from = round_transfer(stages[static_cast<std::size_t>(k - 1)]);
        const Transfer at = round_transfer(to[static_cast<std::size_t>(k - 1)]);
        const std::string name = fmt::format("round {}: {} to {}", k, r, send.to);
        ++id;
        events.push_back({{"name", name},
                          {"cat", kCategory},
                          {"ph", "s"},
                          {"id", id},
                          {"pid", kPid},
                          {"tid", r},
                          {"ts", from.begin * kUs}});
        // "bp": "e" binds the arrow's end to the slice around its time: the receiver's transfer
        events.push_back({{"name", name},
                          {"cat", kCategory},
                          {"ph", "f"},
                          {"bp", "e"},
                          {"id", id},
                          {"pid", kPid},
                          {"tid", send.to},
                          {"ts", std::max(from.begin, at.end) * kUs}});
      }
    }
  return {{"traceEvents", events}, {"displayTimeUnit", "ms"}, {"otherData", about}};
}

} // namespace sortlast::app
