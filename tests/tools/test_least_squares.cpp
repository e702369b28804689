// Calibration's least squares: Lawson-Hanson NNLS and Stark-Parker BVLS against exhaustive
// oracles, NNLS against the old fix-negatives-at-zero solver it replaced; the regularised wrapper
// solve_nonnegative; and the identifiability checks on a calibration Jacobian (rank, condition,
// pivoted-QR order).
#include "tools/calibrate/identifiability.hpp"
#include "tools/calibrate/least_squares.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace sortlast::app;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {
double objective(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  return (A * x - b).squaredNorm();
}

Eigen::MatrixXd columns(const Eigen::MatrixXd& A, const std::vector<Eigen::Index>& cols) {
  Eigen::MatrixXd out(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
  return out;
}

struct Oracle {
  Eigen::VectorXd x;
  double f = std::numeric_limits<double>::infinity();
  int candidates = 0; // subsets whose least-squares point is feasible and satisfies KKT
  // a feasible KKT point: counted, and kept if its objective is the smallest so far
  void consider(double objective_value, const Eigen::VectorXd& point) {
    ++candidates;
    if (objective_value < f) {
      f = objective_value;
      x = point;
    }
  }
};

// Exact NNLS by enumeration: for every subset S of free unknowns, the unconstrained least
// squares on S's columns (the others at 0); keep the feasible points satisfying KKT (no
// gradient pointing into the feasible set from a clamped unknown) and the smallest objective.
Oracle brute_force_nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.cols();
  const double w_tol = 1e-9 * A.norm() * b.norm();
  Oracle best;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    std::vector<Eigen::Index> S;
    for (Eigen::Index j = 0; j < n; ++j)
      if (mask & (1u << j)) S.push_back(j);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    if (!S.empty()) {
      const Eigen::VectorXd xS = columns(A, S).completeOrthogonalDecomposition().solve(b);
      if (xS.minCoeff() < 0) continue; // infeasible
      for (std::size_t k = 0; k < S.size(); ++k)
        x(S[k]) = xS(static_cast<Eigen::Index>(k));
    }
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    bool kkt = true;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!(mask & (1u << j)) && w(j) > w_tol) kkt = false;
    if (kkt) best.consider(objective(A, b, x), x);
  }
  return best;
}

// The solver nnls replaced (tools/calibrate/least_squares.cpp before Eigen), without its prior
// term: solve the normal equations on the free unknowns, fix every negative one at 0 for good,
// repeat. Needs A of full column rank.
Eigen::VectorXd old_fix_negatives_solver(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.cols();
  std::vector<bool> fixed(static_cast<std::size_t>(n), false);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (Eigen::Index round = 0; round <= n; ++round) {
    std::vector<Eigen::Index> free;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!fixed[static_cast<std::size_t>(j)]) free.push_back(j);
    const Eigen::MatrixXd AF = columns(A, free);
    const Eigen::VectorXd y = (AF.transpose() * AF).ldlt().solve(AF.transpose() * b);
    bool negative = false;
    for (std::size_t k = 0; k < free.size(); ++k) {
      const double v = y(static_cast<Eigen::Index>(k));
      x(free[k]) = v < 0 ? 0.0 : v;
      if (v < 0) {
        fixed[static_cast<std::size_t>(free[k])] = true;
        negative = true;
      }
    }
    if (!negative) return x;
  }
  return x;
}

// The fewest iterations nnls needs on (A, b): without a release (or rejection) step, that is
// the number of positive unknowns of the result.
int iterations_needed(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  for (int k = 1;; ++k) {
    try {
      nnls(A, b, k);
      return k;
    } catch (const std::runtime_error&) {
    }
  }
}

void require_kkt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  const double tol = 1e-10 * A.norm() * (b.norm() + A.norm() * x.norm());
  const Eigen::VectorXd w = A.transpose() * (b - A * x);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    INFO(fmt::format("j = {}: x = {}, w = {}", j, x(j), w(j)));
    REQUIRE(x(j) >= 0);
    REQUIRE(w(j) <= tol);
    if (x(j) > 0) REQUIRE(std::fabs(w(j)) <= tol);
  }
}

Eigen::MatrixXd gaussian(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      M(i, j) = g(rng);
  return M;
}
} // namespace

TEST_CASE("nnls equals an exhaustive oracle on 200 seeded random problems", "[least-squares]") {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> pick_m(3, 8), pick_n(1, 5);
  int full_rank = 0, old_worse = 0, released = 0;
  for (int problem = 0; problem < 200; ++problem) {
    const int m = pick_m(rng), n = pick_n(rng);
    const Eigen::MatrixXd A = gaussian(m, n, rng);
    const Eigen::VectorXd b = gaussian(m, 1, rng);
    INFO(fmt::format("problem {}: m = {}, n = {}", problem, m, n));
    const Eigen::VectorXd x = nnls(A, b);
    const Oracle best = brute_force_nnls(A, b);
    REQUIRE(best.candidates >= 1);
    require_kkt(A, b, x);
    const double f = objective(A, b, x);
    REQUIRE(f == Approx(best.f).epsilon(1e-9).margin(1e-12 * b.squaredNorm()));
    if (m >= n) { // full column rank (almost surely): the minimiser is unique
      ++full_rank;
      REQUIRE((x - best.x).norm() <= 1e-7 * std::max(1.0, best.x.norm()));
      if (objective(A, b, old_fix_negatives_solver(A, b)) > best.f * (1 + 1e-6) + 1e-12)
        ++old_worse;
    }
    if (iterations_needed(A, b) > (x.array() > 0).count()) ++released;
  }
  INFO(fmt::format("{} full-rank problems; old solver above the minimum on {}; nnls released an "
                   "unknown on {}",
                   full_rank, old_worse, released));
  CHECK(full_rank > 100);
  CHECK(old_worse > 0);
  CHECK(released > 0);
}

TEST_CASE("the old fix-negatives-at-zero solver misses the minimum that nnls finds",
          "[least-squares]") {
  // Both unconstrained coefficients are negative (A^T A = [2 -1; -1 2], A^T b = (1, -3)), so the
  // old solver clamps both for good and stops at x = 0; but a_1 . b > 0, so the minimum frees
  // x_1: x = (1/2, 0), objective 10 - 1/2.
  Eigen::MatrixXd A(3, 2);
  A << 1, -1, 1, 0, 0, 1;
  const Eigen::Vector3d b(0, 1, -3);
  const Eigen::VectorXd unconstrained = A.colPivHouseholderQr().solve(b);
  REQUIRE(unconstrained.maxCoeff() < 0);
  const Eigen::VectorXd old = old_fix_negatives_solver(A, b);
  CHECK(old.isZero());
  CHECK(objective(A, b, old) == Approx(10.0));
  const Eigen::VectorXd x = nnls(A, b);
  CHECK(x(0) == Approx(0.5).epsilon(1e-14));
  CHECK(x(1) == 0.0);
  CHECK(objective(A, b, x) == Approx(9.5).epsilon(1e-14));
  require_kkt(A, b, x);
  // The same through the regularised wrapper, with a negligible prior.
  LeastSquaresProblem p;
  p.A = {{1, -1}, {1, 0}, {0, 1}};
  p.b = {0, 1, -3};
  p.prior = {1, 1};
  p.scale = {1, 1};
  p.lambda = 1e-12;
  const std::vector<double> y = solve_nonnegative(p);
  CHECK(y[0] == Approx(0.5).epsilon(1e-9));
  CHECK(y[1] == 0.0);
}

TEST_CASE("nnls frees an unknown and clamps it again when a later one takes its place",
          "[least-squares]") {
  // a_1 = 10 u_1 has the largest gradient and enters first (x_1 = 0.05); a_2 then enters, and
  // the two-column solution (-1/12, 5/3) makes x_1 negative: the inner loop must return x_1 to
  // the active set. The minimum is x = (0, 1), with w_1 = -3.
  Eigen::Matrix2d A;
  A << 10, 0.8, 0, 0.6;
  const Eigen::Vector2d b(0.5, 1);
  const Eigen::VectorXd x = nnls(A, b);
  CHECK(x(0) == 0.0);
  CHECK(x(1) == Approx(1.0).epsilon(1e-14));
  require_kkt(A, b, x);
  CHECK(brute_force_nnls(A, b).f == Approx(objective(A, b, x)));
  // Two additions and one release: three iterations, so a limit of two stops it.
  CHECK(iterations_needed(A, b) == 3);
  REQUIRE_THROWS_AS(nnls(A, b, 2), std::runtime_error);
  REQUIRE_THROWS_WITH(nnls(A, b, 2), "nnls: no convergence after 2 iterations");
}

TEST_CASE("nnls equals Eigen's least squares when the unconstrained solution is positive",
          "[least-squares]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick_n(1, 6);
  std::uniform_real_distribution<double> coefficient(0.5, 2.0);
  for (int problem = 0; problem < 50; ++problem) {
    const int n = pick_n(rng);
    const int m = n + std::uniform_int_distribution<int>(0, 6)(rng);
    const Eigen::MatrixXd A = gaussian(m, n, rng);
    Eigen::VectorXd truth(n);
    for (Eigen::Index j = 0; j < n; ++j)
      truth(j) = coefficient(rng);
    const Eigen::VectorXd b = A * truth + 1e-3 * gaussian(m, 1, rng);
    const Eigen::VectorXd ls = A.colPivHouseholderQr().solve(b);
    INFO(fmt::format("problem {}: m = {}, n = {}", problem, m, n));
    REQUIRE(ls.minCoeff() > 0);
    const Eigen::VectorXd x = nnls(A, b);
    REQUIRE((x - ls).norm() <= 1e-10 * ls.norm());
    CHECK(iterations_needed(A, b) == n); // one addition per unknown, no release
  }
}

TEST_CASE("solve_nonnegative stacks the prior rows under the equations", "[least-squares]") {
  std::mt19937 rng(11);
  for (int problem = 0; problem < 20; ++problem) {
    const int m = 2 + problem % 4, n = 1 + problem % 5;
    const Eigen::MatrixXd A = gaussian(m, n, rng);
    const Eigen::VectorXd b = gaussian(m, 1, rng);
    LeastSquaresProblem p;
    p.lambda = 0.3;
    for (Eigen::Index i = 0; i < m; ++i) {
      p.A.emplace_back();
      for (Eigen::Index j = 0; j < n; ++j)
        p.A.back().push_back(A(i, j));
      p.b.push_back(b(i));
    }
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(m + n, n);
    Eigen::VectorXd c(m + n);
    S.topRows(m) = A;
    c.head(m) = b;
    std::uniform_real_distribution<double> positive(0.5, 2.0);
    for (Eigen::Index j = 0; j < n; ++j) {
      p.prior.push_back(positive(rng) - 1.0); // some priors negative
      p.scale.push_back(positive(rng));
      S(m + j, j) = std::sqrt(p.lambda) / p.scale.back();
      c(m + j) = S(m + j, j) * p.prior.back();
    }
    const std::vector<double> x = solve_nonnegative(p);
    const Oracle best = brute_force_nnls(S, c);
    REQUIRE(x.size() == static_cast<std::size_t>(n));
    const Eigen::Map<const Eigen::VectorXd> xv(x.data(), n);
    REQUIRE((xv - best.x).norm() <= 1e-9 * std::max(1.0, best.x.norm()));
    // the documented objective, evaluated term by term
    double f = 0;
    for (std::size_t i = 0; i < p.A.size(); ++i) {
      double r = -p.b[i];
      for (std::size_t j = 0; j < x.size(); ++j)
        r += p.A[i][j] * x[j];
      f += r * r;
    }
    for (std::size_t j = 0; j < x.size(); ++j)
      f += p.lambda * std::pow((x[j] - p.prior[j]) / p.scale[j], 2);
    CHECK(f == Approx(best.f).epsilon(1e-9));
  }
}

TEST_CASE("the prior decides the directions the equations leave undetermined", "[least-squares]") {
  LeastSquaresProblem p;
  p.A = {{1, 1}}; // only the sum is determined
  p.b = {2};
  p.prior = {1.5, 0.5};
  p.scale = {1, 1};
  p.lambda = 1e-6;
  std::vector<double> x = solve_nonnegative(p);
  CHECK(x[0] == Approx(1.5).epsilon(1e-5));
  CHECK(x[1] == Approx(0.5).epsilon(1e-5));
  // no equations at all: the prior, clamped at 0
  p.A.clear();
  p.b.clear();
  p.prior = {2.0, -1.0};
  x = solve_nonnegative(p);
  CHECK(x[0] == Approx(2.0).epsilon(1e-12));
  CHECK(x[1] == 0.0);
}

TEST_CASE("least squares rejects inconsistent input", "[least-squares]") {
  LeastSquaresProblem p;
  p.A = {{1, 2}, {3}};
  p.b = {1, 2};
  p.prior = {1, 1};
  p.scale = {1, 1};
  REQUIRE_THROWS_AS(solve_nonnegative(p), std::invalid_argument);
  p.A = {{1, 2}, {3, 4}};
  p.b = {1};
  REQUIRE_THROWS_AS(solve_nonnegative(p), std::invalid_argument);
  p.b = {1, 2};
  p.scale = {1, 0};
  REQUIRE_THROWS_AS(solve_nonnegative(p), std::invalid_argument);
  p.lambda = 0; // the scale does not matter without the prior term
  REQUIRE_NOTHROW(solve_nonnegative(p));
  REQUIRE_THROWS_AS(nnls(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Ones(3)),
                    std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Identity(2, 2);
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(nnls(bad, Eigen::VectorXd::Ones(2)), std::invalid_argument);
  CHECK(nnls(Eigen::MatrixXd(0, 3), Eigen::VectorXd(0)).isZero());
  CHECK(nnls(Eigen::MatrixXd(3, 0), Eigen::VectorXd::Ones(3)).size() == 0);
}

namespace {
// Exact box-constrained least squares by enumeration: every unknown at its lower bound, at its
// upper bound or free (3^n states); the free ones solve the least squares with the others held;
// keep the points inside the box that satisfy the box's KKT signs, and the smallest objective.
// An infinite bound is never a state.
Oracle brute_force_bvls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const Eigen::Index n = A.cols();
  const double w_tol = 1e-9 * A.norm() * (b.norm() + A.norm() * 10);
  Oracle best;
  int states = 1;
  for (Eigen::Index j = 0; j < n; ++j)
    states *= 3;
  for (int code = 0; code < states; ++code) {
    std::vector<int> state(static_cast<std::size_t>(n)); // 0 lower, 1 upper, 2 free
    bool possible = true;
    for (int j = 0, c = code; j < n; ++j, c /= 3) {
      state[static_cast<std::size_t>(j)] = c % 3;
      if ((c % 3 == 0 && !std::isfinite(lo(j))) || (c % 3 == 1 && !std::isfinite(hi(j))))
        possible = false;
    }
    if (!possible) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<Eigen::Index> F;
    Eigen::VectorXd rhs = b;
    for (Eigen::Index j = 0; j < n; ++j) {
      const int s = state[static_cast<std::size_t>(j)];
      if (s == 2) {
        F.push_back(j);
        continue;
      }
      x(j) = s == 0 ? lo(j) : hi(j);
      rhs -= x(j) * A.col(j);
    }
    if (!F.empty()) {
      const Eigen::VectorXd xF = columns(A, F).completeOrthogonalDecomposition().solve(rhs);
      bool inside = true;
      for (std::size_t k = 0; k < F.size(); ++k) {
        const double v = xF(static_cast<Eigen::Index>(k));
        if (v < lo(F[k]) || v > hi(F[k])) inside = false;
        x(F[k]) = v;
      }
      if (!inside) continue;
    }
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    bool kkt = true;
    for (Eigen::Index j = 0; j < n; ++j) {
      const int s = state[static_cast<std::size_t>(j)];
      if ((s == 0 && w(j) > w_tol) || (s == 1 && w(j) < -w_tol)) kkt = false;
    }
    if (kkt) best.consider(objective(A, b, x), x);
  }
  return best;
}

void require_box_kkt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x,
                     const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const double tol = 1e-10 * A.norm() * (b.norm() + A.norm() * x.norm());
  const Eigen::VectorXd w = A.transpose() * (b - A * x);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    INFO(fmt::format("j = {}: [{}, {}], x = {}, w = {}", j, lo(j), hi(j), x(j), w(j)));
    REQUIRE(x(j) >= lo(j));
    REQUIRE(x(j) <= hi(j));
    if (x(j) == lo(j) && lo(j) < hi(j))
      REQUIRE(w(j) <= tol);
    else if (x(j) == hi(j) && lo(j) < hi(j))
      REQUIRE(w(j) >= -tol);
    else if (lo(j) < hi(j))
      REQUIRE(std::fabs(w(j)) <= tol);
  }
}
} // namespace

TEST_CASE("bvls equals an exhaustive box oracle on 300 seeded random problems", "[least-squares]") {
  std::mt19937 rng(20261218);
  std::uniform_int_distribution<int> pick_m(2, 8), pick_n(1, 5), pick_kind(0, 5);
  std::uniform_real_distribution<double> centre(-1.5, 1.5), width(0.05, 2.0);
  const double inf = std::numeric_limits<double>::infinity();
  int full_rank = 0, on_upper = 0, on_lower = 0, interior = 0;
  for (int problem = 0; problem < 300; ++problem) {
    const int m = pick_m(rng), n = pick_n(rng);
    const Eigen::MatrixXd A = gaussian(m, n, rng);
    const Eigen::VectorXd b = 3.0 * gaussian(m, 1, rng);
    Eigen::VectorXd lo(n), hi(n);
    for (int j = 0; j < n; ++j) {
      const double c = centre(rng), w = width(rng);
      switch (pick_kind(rng)) { // mostly boxes, some half-lines, a few free or fixed unknowns
      case 0:
        lo(j) = c;
        hi(j) = inf;
        break;
      case 1:
        lo(j) = -inf;
        hi(j) = c;
        break;
      case 2:
        lo(j) = -inf;
        hi(j) = inf;
        break;
      case 3:
        lo(j) = c;
        hi(j) = c;
        break;
      default:
        lo(j) = c - w;
        hi(j) = c + w;
        break;
      }
    }
    INFO(fmt::format("problem {}: m = {}, n = {}", problem, m, n));
    const Eigen::VectorXd x = bvls(A, b, lo, hi);
    const Oracle best = brute_force_bvls(A, b, lo, hi);
    REQUIRE(best.candidates >= 1);
    require_box_kkt(A, b, x, lo, hi);
    REQUIRE(objective(A, b, x) == Approx(best.f).epsilon(1e-9).margin(1e-12 * b.squaredNorm()));
    if (m >= n) {
      ++full_rank;
      REQUIRE((x - best.x).norm() <= 1e-7 * std::max(1.0, best.x.norm()));
    }
    for (int j = 0; j < n; ++j) {
      if (lo(j) == hi(j)) continue;
      if (x(j) == hi(j))
        ++on_upper;
      else if (x(j) == lo(j))
        ++on_lower;
      else
        ++interior;
    }
  }
  INFO(fmt::format("{} full rank; unknowns on a lower bound {}, on an upper bound {}, inside {}",
                   full_rank, on_lower, on_upper, interior));
  CHECK(full_rank > 150);
  CHECK(on_lower > 50);
  CHECK(on_upper > 50);
  CHECK(interior > 50);
}

TEST_CASE("bvls holds an unknown at its upper bound where the unconstrained minimum lies above",
          "[least-squares]") {
  // Identity A, b = (2, -1): with x_0 <= 1 and x_1 >= -0.5 both unknowns bind. Coupled:
  // min (x0 + x1 - 1)^2 + (x1 + 1)^2 has its unconstrained minimum at (2, -1); with x0 <= 0.5,
  // x0 binds and x1 solves (x1 - 0.5) + (x1 + 1) = 0, so x1 = -0.25 (by hand).
  Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d b(2, -1);
  const Eigen::VectorXd x = bvls(I, b, Eigen::Vector2d(-5, -0.5), Eigen::Vector2d(1, 5));
  CHECK(x(0) == 1.0);
  CHECK(x(1) == -0.5);
  Eigen::Matrix2d A;
  A << 1, 1, 0, 1;
  const Eigen::Vector2d c(1, -1);
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd y = bvls(A, c, Eigen::Vector2d(-inf, -inf), Eigen::Vector2d(0.5, inf));
  CHECK(y(0) == 0.5);
  CHECK(y(1) == Approx(-0.25).epsilon(1e-14));
  require_box_kkt(A, c, y, Eigen::Vector2d(-inf, -inf), Eigen::Vector2d(0.5, inf));
}

TEST_CASE("bvls rejects bounds that are not an interval", "[least-squares]") {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(2);
  const double inf = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(bvls(A, b, Eigen::Vector2d(0, 2), Eigen::Vector2d(1, 1)),
                      "bvls: bounds of unknown 1 are not an interval lo <= hi");
  REQUIRE_THROWS_AS(bvls(A, b, Eigen::Vector2d(inf, 0), Eigen::Vector2d(inf, 1)),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(bvls(A, b, Eigen::Vector2d(0, std::nan("")), Eigen::Vector2d(1, 1)),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(bvls(A, b, Eigen::Vector3d(0, 0, 0), Eigen::Vector2d(1, 1)),
                    std::invalid_argument);
}

TEST_CASE("analyse_jacobian: rank, condition and singular values of known matrices",
          "[identifiability]") {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(4, 3); // singular values 3, 2, 0.5
  D(0, 1) = 2;
  D(1, 0) = 0.5;
  D(2, 2) = 3;
  Identifiability a = analyse_jacobian(D);
  CHECK(a.rank == 3);
  CHECK(a.condition == Approx(6.0).epsilon(1e-12));
  REQUIRE(a.singular_values.size() == 3);
  CHECK(a.singular_values[0] == Approx(3.0).epsilon(1e-12));
  CHECK(a.singular_values[1] == Approx(2.0).epsilon(1e-12));
  CHECK(a.singular_values[2] == Approx(0.5).epsilon(1e-12));
  CHECK(a.pivot_order == std::vector<int>{2, 1, 0}); // largest column first

  // a duplicated column: rank-deficient, infinitely ill-conditioned
  std::mt19937 rng(3);
  Eigen::MatrixXd J = gaussian(6, 3, rng);
  J.col(2) = J.col(0);
  a = analyse_jacobian(J);
  CHECK(a.rank == 2);
  CHECK(std::isinf(a.condition));
  REQUIRE(a.singular_values.size() == 3);
  CHECK(a.singular_values[2] <= 1e-12 * a.singular_values[0]);

  // more columns than rows
  a = analyse_jacobian(gaussian(2, 3, rng));
  CHECK(a.rank == 2);
  CHECK(std::isinf(a.condition));
  CHECK(a.singular_values.size() == 2);

  // rcond decides what counts as zero
  const Eigen::Matrix2d tiny = Eigen::Vector2d(1.0, 1e-7).asDiagonal();
  CHECK(analyse_jacobian(tiny).rank == 1);
  CHECK(std::isinf(analyse_jacobian(tiny).condition));
  CHECK(analyse_jacobian(tiny, 1e-8).rank == 2);
  CHECK(analyse_jacobian(tiny, 1e-8).condition == Approx(1e7).epsilon(1e-9));
}

namespace {
// Five cells, four parameters: column 2 is half column 0 (collinear), columns 1 and 3 are free.
Eigen::MatrixXd collinear_jacobian() {
  Eigen::MatrixXd J(5, 4);
  J << 1, 0, 0.5, 0, //
      0, 1, 0, 0,    //
      0, 0, 0, 1,    //
      0, 0, 0, 1,    //
      1, 0, 0.5, 0;  //
  return J;
}
} // namespace

TEST_CASE("identifiable_subset drops a collinear column and the ill-determined ones",
          "[identifiability]") {
  const Eigen::MatrixXd J = collinear_jacobian();
  // column 2 is half column 0: pivoting takes 0 (larger) and leaves 2 with nothing new
  const Identifiability a = analyse_jacobian(J);
  CHECK(a.rank == 3);
  CHECK(a.pivot_order.back() == 2);
  CHECK(identifiable_subset(J, 100) == std::vector<int>{0, 1, 3});
  // singular values 1, 0.1, 0.001: the threshold decides how many are kept
  const Eigen::Matrix3d D = Eigen::Vector3d(0.1, 1.0, 0.001).asDiagonal();
  CHECK(identifiable_subset(D, 50) == std::vector<int>{0, 1});
  CHECK(identifiable_subset(D, 1e4) == std::vector<int>{0, 1, 2});
  CHECK(identifiable_subset(D, 1.5) == std::vector<int>{1});
  CHECK(identifiable_subset(Eigen::MatrixXd::Zero(3, 2), 10).empty());
}

TEST_CASE("require_identifiable names the least determined parameters", "[identifiability]") {
  const std::vector<std::string> names = {"scan", "copy", "copy_twin", "encode"};
  Eigen::MatrixXd J = collinear_jacobian();
  REQUIRE_THROWS_AS(require_identifiable(J, names, 1e3), std::invalid_argument);
  REQUIRE_THROWS_WITH(
      require_identifiable(J, names, 1e3),
      StartsWith("calibrate: 4 parameters cannot be determined from 5 target cells (Jacobian "
                 "rank 3, condition inf") &&
          Contains("): fix or tie copy_twin (the least determined)"));
  // well conditioned: no error
  J.col(2) << 0, 0, 1, -1, 0;
  REQUIRE_NOTHROW(require_identifiable(J, names, 1e3));
  // full rank but too ill-conditioned for the threshold
  const Eigen::Matrix2d D = Eigen::Vector2d(1.0, 1e-4).asDiagonal();
  REQUIRE_NOTHROW(require_identifiable(D, {"a", "b"}, 1e5));
  REQUIRE_THROWS_WITH(require_identifiable(D, {"a", "b"}, 1e3),
                      Contains("(Jacobian rank 2, condition 1e+04") &&
                          Contains("fix or tie b (the least determined)"));
  // more parameters than target cells: the trailing pivots are named, in pivot order
  std::mt19937 rng(5);
  const Eigen::MatrixXd W = gaussian(6, 8, rng);
  const std::vector<std::string> eight = {"scan",       "copy",       "run_encode", "composite",
                                          "run_decode", "row_update", "latency",    "bandwidth"};
  const Identifiability a = analyse_jacobian(W);
  const std::string expected = fmt::format("fix or tie {}, {} (the least determined)",
                                           eight[static_cast<std::size_t>(a.pivot_order[6])],
                                           eight[static_cast<std::size_t>(a.pivot_order[7])]);
  REQUIRE_THROWS_WITH(require_identifiable(W, eight, 1e6),
                      StartsWith("calibrate: 8 parameters cannot be determined from 6 target "
                                 "cells (Jacobian rank 6, condition inf") &&
                          Contains(expected));
  REQUIRE_THROWS_AS(require_identifiable(W, names, 1e6), std::invalid_argument); // 4 names, 8
}
