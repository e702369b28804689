#pragma once
// How a recorded work trace is replayed on SimGrid: one actor per processor running the round
// driver (the reference), or a graph of activities with no actor (sim/simgrid/activity_replay.hpp):
// the same results at a fraction of the engine's cost. Live runs always use actors.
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
