#include "least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sortlast::app {

namespace {
// The least-squares solution of A restricted to the passive columns, scattered into a vector of
// A.cols() entries that is 0 outside the passive set.
Eigen::VectorXd solve_passive(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                              const std::vector<bool>& passive) {
  std::vector<Eigen::Index> cols;
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    if (passive[static_cast<std::size_t>(j)]) cols.push_back(j);
  Eigen::MatrixXd AP(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k)
    AP.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
  const Eigen::VectorXd zP = AP.colPivHouseholderQr().solve(b);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(A.cols());
  for (std::size_t k = 0; k < cols.size(); ++k)
    z(cols[k]) = zP(static_cast<Eigen::Index>(k));
  return z;
}
} // namespace

Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations) {
  if (b.size() != A.rows())
    throw std::invalid_argument("nnls: A has " + std::to_string(A.rows()) + " rows but b has " +
                                std::to_string(b.size()) + " entries");
  if (max_iterations < 0) throw std::invalid_argument("nnls: negative iteration limit");
  if (!A.allFinite() || !b.allFinite()) throw std::invalid_argument("nnls: non-finite input");
  const Eigen::Index m = A.rows(), n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  if (n == 0 || m == 0) return x;
  const long limit = max_iterations > 0 ? max_iterations : 3 * static_cast<long>(n);
  const auto nu = static_cast<std::size_t>(n);

  // Rounding in w = A^T (b - A x) is of order eps * ||a_j|| * (||b|| + ||A|| ||x||) per entry.
  const double eps = std::numeric_limits<double>::epsilon();
  const double col_norm = A.colwise().norm().maxCoeff(), a_norm = A.norm(), b_norm = b.norm();
  const double tol_factor = 10.0 * eps * static_cast<double>(std::max(m, n)) * col_norm;

  std::vector<bool> passive(nu, false);
  // Unknowns that, moved into P, did not come out positive (a column numerically in the span of
  // P's): skipped until x changes, as in Lawson and Hanson's code.
  std::vector<bool> rejected(nu, false);
  long iterations = 0;
  const auto count_iteration = [&] {
    if (++iterations > limit)
      throw std::runtime_error("nnls: no convergence after " + std::to_string(limit) +
                               " iterations");
  };
  Eigen::VectorXd w = A.transpose() * (b - A * x);
  for (;;) {
    // Outer loop: free the unknown of Z whose gradient is largest, if any is positive.
    const double tol = tol_factor * (b_norm + a_norm * x.norm());
    Eigen::Index t = -1;
    double best = tol;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (!passive[ju] && !rejected[ju] && w(j) > best) {
        best = w(j);
        t = j;
      }
    }
    if (t < 0) return x; // KKT: w_j <= tol on Z, w_j ~ 0 on P
    count_iteration();
    passive[static_cast<std::size_t>(t)] = true;
    Eigen::VectorXd z = solve_passive(A, b, passive);
    if (!(z(t) > 0)) {
      passive[static_cast<std::size_t>(t)] = false;
      rejected[static_cast<std::size_t>(t)] = true;
      continue;
    }
    // Inner loop: while the subproblem's solution is infeasible, move from x towards z up to the
    // first unknown of P that reaches 0, and return every such unknown to Z.
    for (;;) {
      Eigen::Index first = -1;
      double alpha = 1.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!passive[static_cast<std::size_t>(j)] || z(j) > 0) continue;
        const double d = x(j) - z(j); // > 0 unless x(j) == z(j) == 0
        const double a = d > 0 ? x(j) / d : 0.0;
        if (first < 0 || a < alpha) {
          alpha = a;
          first = j;
        }
      }
      if (first < 0) break; // z is feasible
      count_iteration();
      x += alpha * (z - x);
      x(first) = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        const auto ju = static_cast<std::size_t>(j);
        if (passive[ju] && x(j) <= 0) {
          x(j) = 0;
          passive[ju] = false;
        }
      }
      z = solve_passive(A, b, passive);
    }
    x = z;
    w = A.transpose() * (b - A * x);
    std::fill(rejected.begin(), rejected.end(), false);
  }
}

std::vector<double> solve_nonnegative(const LeastSquaresProblem& p) {
  const std::size_t n = p.prior.size(), m = p.A.size();
  if (p.b.size() != m)
    throw std::invalid_argument("least squares: " + std::to_string(m) + " equations but " +
                                std::to_string(p.b.size()) + " right-hand sides");
  if (p.scale.size() != n)
    throw std::invalid_argument("least squares: " + std::to_string(n) + " priors but " +
                                std::to_string(p.scale.size()) + " scales");
  if (!(p.lambda >= 0) || !std::isfinite(p.lambda))
    throw std::invalid_argument("least squares: lambda must be finite and >= 0");
  const bool regularised = p.lambda > 0;
  const auto rows = static_cast<Eigen::Index>(m + (regularised ? n : 0));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, static_cast<Eigen::Index>(n));
  Eigen::VectorXd b(rows);
  for (std::size_t i = 0; i < m; ++i) {
    if (p.A[i].size() != n)
      throw std::invalid_argument("least squares: equation " + std::to_string(i) + " has " +
                                  std::to_string(p.A[i].size()) + " coefficients, expected " +
                                  std::to_string(n));
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t j = 0; j < n; ++j)
      A(ii, static_cast<Eigen::Index>(j)) = p.A[i][j];
    b(ii) = p.b[i];
  }
  if (regularised) {
    const double root = std::sqrt(p.lambda);
    for (std::size_t j = 0; j < n; ++j) {
      if (!(p.scale[j] > 0))
        throw std::invalid_argument("least squares: scale " + std::to_string(j) + " must be > 0");
      const auto r = static_cast<Eigen::Index>(m + j), jj = static_cast<Eigen::Index>(j);
      A(r, jj) = root / p.scale[j];
      b(r) = root / p.scale[j] * p.prior[j];
    }
  }
  const Eigen::VectorXd x = nnls(A, b);
  return {x.data(), x.data() + x.size()};
}

} // namespace sortlast::app
