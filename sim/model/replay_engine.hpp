#pragma once
// The SimGrid engine a case runs on, live or replayed: one actor per processor running the round
// driver (the reference), or a state machine of activities per processor with no actor
// (sim/simgrid/activity_replay.hpp): the same results within 1e-9, at a fraction of the cost.
#include <fmt/format.h>
#include <stdexcept>
#include <string>

namespace sortlast::sim {

enum class ReplayEngine { Actors, Activities };

inline const char* to_string(ReplayEngine e) {
  return e == ReplayEngine::Actors ? "actors" : "activities";
}

inline ReplayEngine replay_engine_by_name(const std::string& name) {
  if (name == "actors") return ReplayEngine::Actors;
  if (name == "activities") return ReplayEngine::Activities;
  throw std::invalid_argument(
      fmt::format("replay engine '{}': expected actors or activities", name));
}

} // namespace sortlast::sim
