#pragma once
// Small dense non-negative least squares for calibration.
//
// nnls(A, b) solves  min_x ||A x - b||^2  subject to  x >= 0  by Lawson and Hanson's active-set
// algorithm (Solving Least Squares Problems, 1974, ch. 23, algorithm NNLS). It keeps a passive
// set P (unknowns free to move) and an active set Z (unknowns held at 0). Each outer step moves
// into P the unknown of Z whose gradient w_j = (A^T (b - A x))_j is most positive; the
// unconstrained subproblem on P's columns is solved with a column-pivoted Householder QR (never
// the normal equations). If that solution z has a non-positive entry, the inner loop moves x
// towards z as far as feasibility allows and returns to Z every unknown that reached 0: so an
// unknown once freed can be clamped again, and one clamped can be freed again later, which is
// what makes the result the true constrained minimum.
//
// The result satisfies the Karush-Kuhn-Tucker conditions of the problem, with w = A^T (b - A x)
// (minus half the gradient of the objective):
//   x_j >= 0          for every j   (feasibility)
//   w_j <= 0          for every j   (no feasible direction decreases the objective)
//   x_j * w_j = 0     for every j   (w_j = 0 where x_j > 0: complementary slackness)
// up to a rounding tolerance of order 10 * eps * max(m, n) * ||A|| * (||b|| + ||A|| ||x||) on w.
// The problem is convex, so these conditions characterise its minimum; the minimiser is unique
// when A has full column rank (the objective value always is).
//
// solve_nonnegative(p) minimises
//   sum_i (A_i . x - b_i)^2 + lambda * sum_j ((x_j - prior_j) / scale_j)^2,  x >= 0,
// by stacking the rows sqrt(lambda) / scale_j * (x_j - prior_j) under A and calling nnls. The
// weak prior term only decides the directions the equations leave undetermined (and makes the
// stacked matrix of full column rank, so the minimiser is unique, when lambda > 0).
#include <Eigen/Dense>

#include <vector>

namespace sortlast::app {

struct LeastSquaresProblem {
  std::vector<std::vector<double>> A; // one row per equation, prior.size() entries each
  std::vector<double> b;              // one per equation
  std::vector<double> prior, scale;   // one per unknown; scale > 0 where lambda > 0
  double lambda = 1e-6;
};

// The non-negative minimiser of the regularised problem above, one entry per unknown. Throws
// std::invalid_argument on inconsistent sizes, a negative lambda, a non-positive scale (with
// lambda > 0) or non-finite input; std::runtime_error if nnls does not converge.
std::vector<double> solve_nonnegative(const LeastSquaresProblem& p);

// Lawson-Hanson NNLS: argmin ||A x - b||_2 subject to x >= 0 (A is m x n, b has m entries).
// max_iterations bounds the number of passive-set subproblems solved (0: 3 * n, as in Lawson
// and Hanson's code); past it, throws std::runtime_error("nnls: no convergence after K
// iterations"). Throws std::invalid_argument if b.size() != A.rows(), max_iterations < 0 or the
// input is not finite. n = 0 gives an empty vector, m = 0 the zero vector.
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations = 0);

} // namespace sortlast::app
