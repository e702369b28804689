#include "tools/calibrate/least_squares.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sortlast::app {

namespace {
enum class Status { lower, upper, free };

// The least-squares solution on the free columns with every bound unknown held at its value in
// x: argmin ||A_F z_F - (b - A_B x_B)||, returned with z_B = x_B.
Eigen::VectorXd solve_free(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                           const std::vector<Status>& status, const Eigen::VectorXd& x) {
  std::vector<Eigen::Index> cols;
  Eigen::VectorXd rhs = b;
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    if (status[static_cast<std::size_t>(j)] == Status::free)
      cols.push_back(j);
    else if (x(j) != 0)
      rhs -= x(j) * A.col(j);
  }
  Eigen::VectorXd z = x;
  if (cols.empty()) return z;
  Eigen::MatrixXd AF(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k)
    AF.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
  const Eigen::VectorXd zF = AF.colPivHouseholderQr().solve(rhs);
  for (std::size_t k = 0; k < cols.size(); ++k)
    z(cols[k]) = zF(static_cast<Eigen::Index>(k));
  return z;
}

// Inner loop: while the free subproblem's solution z leaves the box, move from x towards z up
// to the first free unknown that reaches a bound, and bind every free unknown at a bound.
// Returns the free subproblem's solution inside the box.
template <class CountIteration>
Eigen::VectorXd settle_in_box(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                              const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                              Eigen::VectorXd& x, std::vector<Status>& status, Eigen::VectorXd z,
                              const CountIteration& count_iteration) {
  const Eigen::Index n = x.size();
  for (;;) {
    Eigen::Index first = -1;
    double alpha = 1.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (status[static_cast<std::size_t>(j)] != Status::free) continue;
      double a = 0;
      if (z(j) <= lo(j))
        a = x(j) > z(j) ? (x(j) - lo(j)) / (x(j) - z(j)) : 0.0;
      else if (z(j) >= hi(j))
        a = z(j) > x(j) ? (hi(j) - x(j)) / (z(j) - x(j)) : 0.0;
      else
        continue;
      if (first < 0 || a < alpha) {
        alpha = a;
        first = j;
      }
    }
    if (first < 0) return z; // z is inside the box
    count_iteration();
    x += alpha * (z - x);
    x(first) = z(first) <= lo(first) ? lo(first) : hi(first);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (status[ju] != Status::free) continue;
      if (x(j) <= lo(j)) {
        x(j) = lo(j);
        status[ju] = Status::lower;
      } else if (x(j) >= hi(j)) {
        x(j) = hi(j);
        status[ju] = Status::upper;
      }
    }
    z = solve_free(A, b, status, x);
  }
}

// The problem's shapes agree, its data are finite and every bound pair is an interval.
void check_problem(const std::string& who, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                   const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int max_iterations) {
  if (b.size() != A.rows())
    throw std::invalid_argument(who + ": A has " + std::to_string(A.rows()) + " rows but b has " +
                                std::to_string(b.size()) + " entries");
  if (lo.size() != A.cols() || hi.size() != A.cols())
    throw std::invalid_argument(who + ": A has " + std::to_string(A.cols()) +
                                " columns but the bounds have " + std::to_string(lo.size()) +
                                " and " + std::to_string(hi.size()) + " entries");
  if (max_iterations < 0) throw std::invalid_argument(who + ": negative iteration limit");
  if (!A.allFinite() || !b.allFinite()) throw std::invalid_argument(who + ": non-finite input");
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    if (std::isnan(lo(j)) || std::isnan(hi(j)) || !(lo(j) <= hi(j)) ||
        lo(j) == std::numeric_limits<double>::infinity() ||
        hi(j) == -std::numeric_limits<double>::infinity())
      throw std::invalid_argument(who + ": bounds of unknown " + std::to_string(j) +
                                  " are not an interval lo <= hi");
}

// The start: every unknown at a finite bound (the lower first), as Lawson and Hanson start at
// 0; one with no finite bound starts free at 0. Returns whether any starts free.
bool start_at_bounds(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXd& x,
                     std::vector<Status>& status) {
  bool any_free = false;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (std::isfinite(lo(j))) {
      x(j) = lo(j);
      status[ju] = Status::lower;
    } else if (std::isfinite(hi(j))) {
      x(j) = hi(j);
      status[ju] = Status::upper;
    } else {
      x(j) = 0;
      status[ju] = Status::free;
      any_free = true;
    }
  }
  return any_free;
}

Eigen::VectorXd bounded_least_squares(const char* name, const Eigen::MatrixXd& A,
                                      const Eigen::VectorXd& b, const Eigen::VectorXd& lo,
                                      const Eigen::VectorXd& hi, int max_iterations) {
  const std::string who(name);
  check_problem(who, A, b, lo, hi, max_iterations);
  const Eigen::Index m = A.rows(), n = A.cols();
  const auto nu = static_cast<std::size_t>(n);
  Eigen::VectorXd x(n);
  std::vector<Status> status(nu);
  const bool any_free = start_at_bounds(lo, hi, x, status);
  if (n == 0 || m == 0) return x;
  const long limit = max_iterations > 0 ? max_iterations : 3 * static_cast<long>(n);

  // Rounding in w = A^T (b - A x) is of order eps * ||a_j|| * (||b|| + ||A|| ||x||) per entry.
  const double eps = std::numeric_limits<double>::epsilon();
  const double col_norm = A.colwise().norm().maxCoeff(), a_norm = A.norm(), b_norm = b.norm();
  const double tol_factor = 10.0 * eps * static_cast<double>(std::max(m, n)) * col_norm;

  // Unknowns that, freed, did not move off their bound (a column numerically in the span of the
  // free ones'): skipped until x changes, as in Lawson and Hanson's code.
  std::vector<bool> rejected(nu, false);
  long iterations = 0;
  const auto count_iteration = [&] {
    if (++iterations > limit)
      throw std::runtime_error(who + ": no convergence after " + std::to_string(limit) +
                               " iterations");
  };
  const auto settle = [&](Eigen::VectorXd z) {
    return settle_in_box(A, b, lo, hi, x, status, std::move(z), count_iteration);
  };
  if (any_free) x = settle(solve_free(A, b, status, x));
  Eigen::VectorXd w = A.transpose() * (b - A * x);
  for (;;) {
    // Outer loop: free the bound unknown whose gradient points most into the box, if any does
    // (w_j > 0 at a lower bound, w_j < 0 at an upper one).
    const double tol = tol_factor * (b_norm + a_norm * x.norm());
    Eigen::Index t = -1;
    double best = tol;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      if (status[ju] == Status::free || rejected[ju] || lo(j) == hi(j)) continue;
      const double into = status[ju] == Status::lower ? w(j) : -w(j);
      if (into > best) {
        best = into;
        t = j;
      }
    }
    if (t < 0) return x; // KKT: w_j <= tol at lower bounds, >= -tol at upper ones, ~0 if free
    count_iteration();
    const auto tu = static_cast<std::size_t>(t);
    const Status was = status[tu];
    status[tu] = Status::free;
    Eigen::VectorXd z = solve_free(A, b, status, x);
    if (was == Status::lower ? !(z(t) > lo(t)) : !(z(t) < hi(t))) {
      status[tu] = was;
      rejected[tu] = true;
      continue;
    }
    x = settle(z);
    w = A.transpose() * (b - A * x);
    std::fill(rejected.begin(), rejected.end(), false);
  }
}
} // namespace

Eigen::VectorXd bvls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& lo,
                     const Eigen::VectorXd& hi, int max_iterations) {
  return bounded_least_squares("bvls", A, b, lo, hi, max_iterations);
}

Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations) {
  const Eigen::Index n = A.cols();
  return bounded_least_squares(
      "nnls", A, b, Eigen::VectorXd::Zero(n),
      Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity()), max_iterations);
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
