#include "sim/model/system_model.hpp"

#include <cmath>

namespace sortlast::sim {

HostNoise::HostNoise(const NoiseSpec& spec, std::uint64_t seed, int host, int rank)
    : on_(spec.any()), spec_(spec) {
  // the detour phase from (seed, host), the jitter stream from (seed, processor); each
  // generator starts from the first draw of one seeded by the mixed pair
  const std::uint64_t h = seed * 0xd1b54a32d192ed03ULL ^ (static_cast<std::uint64_t>(host) + 1);
  const double u = double(SplitMix64(SplitMix64(h).next()).next() >> 11) * 0x1.0p-53; // [0, 1)
  phase_ = u * spec_.detour_period_s;
  const std::uint64_t r = seed * 0x9e6c63d0676a9a99ULL ^ (static_cast<std::uint64_t>(rank) + 1);
  rng_ = SplitMix64(SplitMix64(r).next());
}

double HostNoise::exponential() {
  const double u = double(rng_.next() >> 11) * 0x1.0p-53; // [0, 1)
  return -std::log1p(-u);
}

double HostNoise::compute_span(double start, double seconds) {
  if (!on_ || seconds <= 0) return seconds;
  double work = seconds;
  if (spec_.compute_jitter > 0) work *= 1.0 + spec_.compute_jitter * exponential();
  if (spec_.detour_period_s > 0 && spec_.detour_duration_s > 0)
    return finish_with_detours(start, work, spec_.detour_period_s, spec_.detour_duration_s,
                               phase_) -
           start;
  return work;
}

double HostNoise::message_delay() {
  if (!on_ || !(spec_.message_jitter_s > 0)) return 0;
  return spec_.message_jitter_s * exponential();
}

double finish_with_detours(double start, double work, double period, double duration,
                           double phase) {
  if (!(period > 0) || !(duration > 0) || work <= 0) return start + work;
  const double busy = period - duration; // CPU time available per period
  // the detour period containing `start`: [p0, p0 + period), detour at its beginning
  const double j = std::floor((start - phase) / period);
  double t = phase + j * period; // beginning of the detour of this period
  double done = 0;
  // the part of this period after `start`
  const double avail_from = std::max(start, t + duration);
  const double first = t + period - avail_from; // available CPU left in this period
  if (work <= first) return avail_from + work;
  done = first;
  t += period;
  // whole periods, then the rest after one more detour
  const double whole = std::floor((work - done) / busy);
  t += whole * period;
  done += whole * busy;
  const double rest = work - done;
  if (rest <= 0) return t; // done exactly as the next detour begins
  return t + duration + rest;
}

} // namespace sortlast::sim
