#pragma once
// Small dense least squares for calibration: minimise
//   sum_i (A_i . x - b_i)^2 + lambda * sum_j ((x_j - prior_j) / scale_j)^2,  x >= 0,
// by solving the regularised normal equations and fixing negative unknowns at 0 (active set).
// The weak prior term only decides the directions the equations leave undetermined.
#include <vector>

namespace sortlast::app {

struct LeastSquaresProblem {
  std::vector<std::vector<double>> A; // one row per equation
  std::vector<double> b;
  std::vector<double> prior, scale; // one per unknown
  double lambda = 1e-6;
};

std::vector<double> solve_nonnegative(const LeastSquaresProblem& p);

} // namespace sortlast::app
