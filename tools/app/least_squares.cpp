#include "least_squares.hpp"

#include <cmath>
#include <stdexcept>

namespace sortlast::app {

namespace {
// Solves M y = r in place (Gaussian elimination with partial pivoting).
std::vector<double> solve_dense(std::vector<std::vector<double>> M, std::vector<double> r) {
  const std::size_t n = r.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t i = c + 1; i < n; ++i)
      if (std::fabs(M[i][c]) > std::fabs(M[piv][c])) piv = i;
    if (std::fabs(M[piv][c]) < 1e-300) throw std::runtime_error("calibration: singular system");
    std::swap(M[c], M[piv]);
    std::swap(r[c], r[piv]);
    for (std::size_t i = c + 1; i < n; ++i) {
      const double f = M[i][c] / M[c][c];
      for (std::size_t k = c; k < n; ++k)
        M[i][k] -= f * M[c][k];
      r[i] -= f * r[c];
    }
  }
  std::vector<double> y(n);
  for (std::size_t i = n; i-- > 0;) {
    double s = r[i];
    for (std::size_t k = i + 1; k < n; ++k)
      s -= M[i][k] * y[k];
    y[i] = s / M[i][i];
  }
  return y;
}
} // namespace

std::vector<double> solve_nonnegative(const LeastSquaresProblem& p) {
  const std::size_t n = p.prior.size();
  std::vector<bool> fixed(n, false);
  std::vector<double> x(n, 0.0);
  for (std::size_t round = 0; round <= n; ++round) {
    std::vector<std::size_t> free;
    for (std::size_t j = 0; j < n; ++j)
      if (!fixed[j]) free.push_back(j);
    std::vector<std::vector<double>> M(free.size(), std::vector<double>(free.size(), 0.0));
    std::vector<double> r(free.size(), 0.0);
    for (std::size_t a = 0; a < free.size(); ++a) {
      const std::size_t ja = free[a];
      for (std::size_t i = 0; i < p.A.size(); ++i) {
        r[a] += p.A[i][ja] * p.b[i];
        for (std::size_t c = 0; c < free.size(); ++c)
          M[a][c] += p.A[i][ja] * p.A[i][free[c]];
      }
      const double w = p.lambda / (p.scale[ja] * p.scale[ja]);
      M[a][a] += w;
      r[a] += w * p.prior[ja];
    }
    const std::vector<double> y = solve_dense(M, r);
    bool negative = false;
    for (std::size_t a = 0; a < free.size(); ++a) {
      x[free[a]] = y[a];
      if (y[a] < 0) {
        fixed[free[a]] = true;
        x[free[a]] = 0;
        negative = true;
      }
    }
    if (!negative) return x;
  }
  return x;
}

} // namespace sortlast::app
