#pragma once
// One case's timelines in the Trace Event Format (the JSON that Perfetto's UI and
// chrome://tracing open): a track per processor, a complete event ("ph": "X") per copy, wait,
// transfer and composite interval and one for the finish, and a flow ("ph": "s" then "f") per
// message of the schedule, from the sender's transfer to the receiver's. Times in microseconds
// of simulated time from the case's start. Paje (SimGrid's own tracer, --paje) stays beside it.
#include "compositing/schedule.hpp"
#include "sim/model/timeline.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sortlast::app {

// `title` names the process track (the case: method, n, view); `about` goes to "otherData".
nlohmann::json chrome_trace(const std::vector<sim::ActorTimeline>& timelines,
                            const Schedule& schedule, const std::string& title,
                            const nlohmann::json& about);

} // namespace sortlast::app
