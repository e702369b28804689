#include "sim/analytic/analytic_model.hpp"

#include "compositing/schedule.hpp"

#include <cmath>

namespace sortlast::sim {

double takeuchi_nall(double p, double p0, int n) {
  const int s = binary_swap_stages(n);
  double pk = p0, nall = 0;
  for (int k = 1; k <= s; ++k) {
    nall += pk / 2.0;
    pk = p > 0 ? pk * (1.0 - std::ldexp(1.0, k - 2) * pk / p) : 0.0;
  }
  return nall;
}

double ma_nall(double p0, int n) {
  const int s = binary_swap_stages(n);
  double sum = 0;
  for (int k = 0; k < s; ++k)
    sum += std::pow(2.0, -k / 3.0);
  return p0 / 2.0 * sum;
}

Breakdown analytic_breakdown(double nall, const CostModel& costs, const PlatformSpec& platform) {
  Breakdown b;
  b.cpy = costs.copy_per_pixel * nall;
  b.com = 16.0 / platform.bandwidth_Bps * nall;
  b.cal = costs.over_per_pixel * nall;
  return b;
}

} // namespace sortlast::sim
