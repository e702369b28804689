// The noise model's arithmetic (sim/model/system_model.hpp), without an engine.
#include "sim/model/system_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace sortlast::sim;

namespace {
// Oracle: walk time in tiny steps, counting only the steps outside every detour.
double finish_by_stepping(double start, double work, double period, double duration, double phase,
                          double dt) {
  double t = start, done = 0;
  while (done < work - 1e-12) {
    const double in_period = std::fmod(std::fmod(t - phase, period) + period, period);
    if (in_period >= duration) done += dt;
    t += dt;
  }
  return t;
}
} // namespace

TEST_CASE("a computation ends later by exactly the detours it overlaps", "[noise]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const double period = 1.0, duration = 0.05 + 0.4 * u(rng), phase = u(rng);
    const double start = 3.0 * u(rng), work = 4.0 * u(rng);
    const double dt = 2e-5;
    // the stepping oracle is off by up to one step per detour boundary it crosses
    const double boundaries = 2 * (std::ceil(work / (period - duration)) + 2);
    INFO("start " << start << " work " << work << " duration " << duration << " phase " << phase);
    CHECK(finish_with_detours(start, work, period, duration, phase) ==
          Approx(finish_by_stepping(start, work, period, duration, phase, dt))
              .margin(boundaries * dt));
  }
}

TEST_CASE("detour edge cases: inside a detour, exact fits, no detours", "[noise]") {
  // starts inside the detour [0, 0.2): waits for its end
  CHECK(finish_with_detours(0.1, 0.5, 1.0, 0.2, 0.0) == Approx(0.7));
  // exactly one period's CPU: ends as the next detour begins
  CHECK(finish_with_detours(0.2, 0.8, 1.0, 0.2, 0.0) == Approx(1.0));
  // two periods' CPU from a detour's end: two periods later
  CHECK(finish_with_detours(0.2, 1.6, 1.0, 0.2, 0.0) == Approx(2.0));
  // a little more: past one more detour
  CHECK(finish_with_detours(0.2, 1.7, 1.0, 0.2, 0.0) == Approx(2.3));
  // zero duration or period: no effect at all (bit for bit)
  CHECK(finish_with_detours(0.3, 0.25, 1.0, 0.0, 0.5) == 0.3 + 0.25);
  CHECK(finish_with_detours(0.3, 0.25, 0.0, 0.1, 0.5) == 0.3 + 0.25);
}

TEST_CASE("host noise: the same seed and host draw the same, others differ", "[noise]") {
  NoiseSpec spec;
  spec.compute_jitter = 0.1;
  spec.message_jitter_s = 1e-5;
  spec.detour_period_s = 1e-2;
  spec.detour_duration_s = 1e-4;
  auto draws = [&](std::uint64_t seed, int host) {
    HostNoise h(spec, seed, host, host);
    std::vector<double> out;
    for (int i = 0; i < 50; ++i) {
      out.push_back(h.compute_span(0.001 * i, 1e-3));
      out.push_back(h.message_delay());
    }
    return out;
  };
  CHECK(draws(3, 5) == draws(3, 5));
  CHECK(draws(3, 5) != draws(4, 5));
  CHECK(draws(3, 5) != draws(3, 6));
  // two processors of one node: the same detours, their own jitter
  {
    NoiseSpec detours_only = spec;
    detours_only.compute_jitter = 0;
    detours_only.message_jitter_s = 0;
    HostNoise a(detours_only, 3, 5, 10), b(detours_only, 3, 5, 11);
    for (int i = 0; i < 20; ++i)
      REQUIRE(a.compute_span(0.0013 * i, 1e-3) == b.compute_span(0.0013 * i, 1e-3));
    HostNoise c(spec, 3, 5, 10), d(spec, 3, 5, 11);
    CHECK(c.compute_span(0.0, 1e-3) != d.compute_span(0.0, 1e-3));
  }
  // the jitter only delays, and its mean is close to 1 + compute_jitter
  spec.detour_duration_s = 0;
  HostNoise h(spec, 11, 0, 0);
  double sum = 0;
  const int k = 20000;
  for (int i = 0; i < k; ++i) {
    const double w = h.compute_span(0.0, 1.0);
    REQUIRE(w >= 1.0);
    sum += w;
  }
  CHECK(sum / k == Approx(1.1).epsilon(0.01));
}

TEST_CASE("noise with every parameter zero is off, and changes nothing", "[noise]") {
  NoiseSpec zero;
  zero.detour_period_s = 1e-2; // a period with zero duration: no detours
  CHECK_FALSE(zero.any());
  HostNoise h(zero, 1, 0, 0);
  CHECK_FALSE(h.enabled());
  CHECK(h.compute_span(0.123, 4.5e-3) == 4.5e-3);
  CHECK(h.message_delay() == 0.0);
}
