#pragma once
// What each actor measured, stage by stage, in simulated seconds.
#include <cstdint>
#include <vector>

namespace sortlast::sim {

// One interval of a processor's round, as the study's Fig. 4 draws them.
enum class Phase { Copy, Wait, Transfer, Composite };
const char* to_string(Phase p);
struct Interval {
  Phase phase;
  double begin, end; // simulated seconds from the case's origin
};

struct StageTiming {
  double start = 0; // simulated time the stage began, from the case's origin
  double cpy = 0;   // packing (charged compute)
  double syn = 0;   // blocked until the partner was ready: transfer start - post
  double com = 0;   // transfers: header, then data
  double cal = 0;   // compositing (charged compute)
  std::uint64_t bytes_sent = 0;
  // the round's intervals in order, tiling [start, end of its composite]: copy, then per
  // exchange phase (headers, then data if any) a wait and a transfer, then composite
  std::vector<Interval> intervals;
};

struct ActorTimeline {
  std::vector<StageTiming> stages;
  double end = 0; // simulated time the actor finished its last stage, from the case's origin
};

// The study's five-part breakdown of one processor, in seconds.
struct Breakdown {
  double cpy = 0, syn = 0, com = 0, cal = 0, fin = 0;
  double all() const { return cpy + syn + com + cal + fin; }
};

// T_fin = end of the slowest actor - end of this actor.
inline std::vector<Breakdown> breakdowns(const std::vector<ActorTimeline>& actors) {
  double last = 0;
  for (const ActorTimeline& a : actors)
    last = std::max(last, a.end);
  std::vector<Breakdown> out;
  for (const ActorTimeline& a : actors) {
    Breakdown b;
    for (const StageTiming& s : a.stages) {
      b.cpy += s.cpy;
      b.syn += s.syn;
      b.com += s.com;
      b.cal += s.cal;
    }
    b.fin = last - a.end;
    out.push_back(b);
  }
  return out;
}

inline const char* to_string(Phase p) {
  switch (p) {
  case Phase::Copy:
    return "copy";
  case Phase::Wait:
    return "wait";
  case Phase::Transfer:
    return "transfer";
  case Phase::Composite:
    return "composite";
  }
  return "?";
}

} // namespace sortlast::sim
