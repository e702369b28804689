#pragma once
// The reference study's analytic model (its section 3.3) and Ma et al.'s older estimate.
//   P_0 = p n^(-2/3) (or measured), P_k = P_(k-1) (1 - 2^(k-2) P_(k-1) / p),
//   N_all = sum_(k=1..log2 n) P_(k-1) / 2 pixels sent per processor,
//   T_all = (t_cpy + t_com + t_cal) N_all, T_syn = T_fin = 0;
//   Ma: N_all = P_0 / 2 sum_(k=0..log2 n - 1) 2^(-k/3).
#include "sim/model/cost_model.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/timeline.hpp"

#include <cmath>

namespace sortlast::sim {

double takeuchi_nall(double p, double p0, int n);
double ma_nall(double p0, int n);
inline double p0_block_model(double p, int n) {
  return p * std::pow(double(n), -2.0 / 3.0);
}

// Per-pixel costs: copy on the send side, over on the receive side, 16 bytes on the network
// (the platform's bandwidth; latency is not part of the model).
Breakdown analytic_breakdown(double nall, const CostModel& costs, const PlatformSpec& platform);

} // namespace sortlast::sim
