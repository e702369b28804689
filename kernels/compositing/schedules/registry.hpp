#pragma once
// The one place that selects a schedule by name. Every schedule is one file in this folder
// with one factory, listed by one line in schedule_list.def; the factory returns null for a
// name that is not its own and throws std::invalid_argument for one it cannot run (e.g. an n
// it does not allow).
#include "compositing/schedule.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace sortlast {

#define SORTLAST_SCHEDULE(factory, pattern, summary)                                               \
  std::unique_ptr<Schedule> factory(std::string_view name, const ScheduleRequest& request);
#include "compositing/schedules/schedule_list.def"
#undef SORTLAST_SCHEDULE

struct ScheduleInfo {
  std::string_view pattern, summary;
};
const std::vector<ScheduleInfo>& schedule_list();

// Throws std::invalid_argument naming the valid schedules for an unknown name.
std::unique_ptr<Schedule> make_schedule(std::string_view name, const ScheduleRequest& request);
// The schedules that run n processors, as names a method takes ("23swap, directsend, tree,
// radixk4x4x3" for 48): for a message that refuses an n. Each is checked by make_schedule.
std::vector<std::string> schedules_for_n(int n);
// The tree a schedule composites over for n processors (the decomposition must follow it).
CompositingTree schedule_tree(std::string_view name, int n);

} // namespace sortlast
