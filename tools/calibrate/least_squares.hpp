#pragma once
// Small dense bounded and non-negative least squares for calibration (Eigen 3.4 has neither).
//
// bvls(A, b, lo, hi) solves  min_x ||A x - b||^2  subject to  lo <= x <= hi  by Stark and
// Parker's bounded-variable least squares ("Bounded-variable least-squares: an algorithm and
// applications", Computational Statistics 10, 1995), the generalisation of Lawson and Hanson's
// NNLS below to two bounds: every unknown is free or held at its lower or its upper bound; an
// outer step frees the bound unknown whose gradient points furthest into the box, the inner
// loop moves towards the free subproblem's solution and binds every unknown that reaches a
// bound. Its KKT conditions, with w = A^T (b - A x): lo <= x <= hi; w_j <= 0 where x_j = lo_j
// < hi_j; w_j >= 0 where x_j = hi_j > lo_j; w_j = 0 where lo_j < x_j < hi_j (same tolerance as
// below). A bound may be infinite (lo = -inf or hi = +inf); lo_j = hi_j fixes x_j. An unknown
// that ends on a bound is exactly equal to it. nnls(A, b) is bvls(A, b, 0, +inf).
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

// Stark-Parker BVLS: argmin ||A x - b||_2 subject to lo <= x <= hi (one bound pair per column).
// Same iteration limit and errors as nnls (messages start "bvls:"), and std::invalid_argument
// if a bound pair is not an interval (lo > hi, NaN, lo = +inf or hi = -inf).
Eigen::VectorXd bvls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& lo,
                     const Eigen::VectorXd& hi, int max_iterations = 0);

} // namespace sortlast::app
