#pragma once
// What a real cluster adds to the compositing's own work: operating-system noise and the MPI
// library's protocol. Both are physical mechanisms with their own parameters, read from the
// platform file ([noise] and [mpi]); neither has a free constant fitted to a table cell.
//
// Noise, in the style of LogGOPSim's noise injection (Hoefler, Schneider, Lumsdaine, SC10) and
// the ASCI Q study (Petrini, Kerbyson, Pakin, SC03):
// - detours: every host loses its CPU for `detour_duration_s` every `detour_period_s` (a timer
//   interrupt, a daemon), at a phase drawn per host; a computation that spans a detour ends
//   that much later;
// - jitter: every computation takes (1 + compute_jitter * E) times its cost and every message
//   is posted message_jitter_s * E later, E drawn from Exp(1) per operation (noise only delays).
// A post held up by message jitter counts as waiting (T_syn); the protocol's CPU overhead as
// transfer (T_com).
// Deterministic per seed: the same seed gives the same draws on every machine (splitmix64 and
// the C library's log1p; no std:: distributions, whose algorithms differ between libraries).
//
// Protocol (LogGP's o, and MPICH-class eager / rendezvous):
// - every message posted and every message received costs `overhead_s` of CPU;
// - a message of at most `eager_threshold_bytes` is eager: it flows as soon as it is posted
//   (SimGrid's permanent receivers) and the receiver finds it buffered;
// - a larger message is rendezvous: the receiver, once it has posted its receive, sends a
//   clear-to-send of `control_bytes` and the data leaves only when it arrives (the header that
//   precedes every data message plays the request-to-send).
// Without an [mpi] table the protocol is "ideal": no overhead, and every transfer starts when
// both sides have posted, with no hand-shake (the model of earlier versions).
#include "compositing/synthetic.hpp" // SplitMix64

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace sortlast::sim {

struct NoiseSpec {
  double detour_period_s = 0;   // 0: no detours
  double detour_duration_s = 0; // < detour_period_s
  double compute_jitter = 0;    // mean extra fraction of every computation
  double message_jitter_s = 0;  // mean delay before every message is posted
  bool any() const {
    return (detour_period_s > 0 && detour_duration_s > 0) || compute_jitter > 0 ||
           message_jitter_s > 0;
  }
};

struct ProtocolSpec {
  bool ideal = true; // no [mpi] table
  double overhead_s = 0;
  std::uint64_t eager_threshold_bytes = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t control_bytes = 0; // a clear-to-send
  bool eager(std::uint64_t bytes) const { return bytes <= eager_threshold_bytes; }
};

// Draws of one host for one seed: reproducible, independent between hosts and seeds.
class HostNoise {
public:
  HostNoise() = default; // no noise
  // `host`: the node (its detours hit both of its processors at the same phase); `rank`: the
  // processor (its own jitter draws).
  HostNoise(const NoiseSpec& spec, std::uint64_t seed, int host, int rank);

  // Wall time a computation of `seconds` of CPU takes when it starts at `start`: its jitter,
  // then every detour it overlaps.
  double compute_span(double start, double seconds);
  // Delay before the next message is posted.
  double message_delay();
  bool enabled() const { return on_; }

private:
  double exponential(); // Exp(1)

  bool on_ = false;
  NoiseSpec spec_;
  double phase_ = 0;  // first detour of this host begins at phase_ (mod period)
  SplitMix64 rng_{0}; // this processor's jitter draws
};

// The end of a computation of `work` seconds started at `start` on a CPU that is unavailable
// during [phase + j * period, phase + j * period + duration) for every integer j.
double finish_with_detours(double start, double work, double period, double duration, double phase);

} // namespace sortlast::sim
