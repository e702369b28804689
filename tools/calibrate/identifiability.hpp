#pragma once
// Which parameters a calibration's target cells can determine, from the fit's Jacobian J: one
// row per target cell, one column per parameter, scaled so that each column holds relative
// sensitivities d cell / d log(parameter) (so the columns are comparable whatever the
// parameters' units).
//
// The singular values of J say how many independent directions of parameter space the data pin
// down (the rank) and how much the least determined direction is amplified against the best one
// (the condition number). Column-pivoted Householder QR orders the parameters greedily: at each
// step, the column with the largest component orthogonal to the columns already chosen, so the
// leading pivots are the best determined parameters and the trailing ones the least.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace sortlast::app {

struct Identifiability {
  int rank = 0;         // singular values > rcond * the largest
  double condition = 0; // largest / smallest singular value; infinity if rank < J.cols()
  std::vector<double> singular_values; // min(rows, cols) of them, in decreasing order
  // Column indices in order of how well the data determine them (best first): the column
  // permutation of Eigen's ColPivHouseholderQR of J.
  std::vector<int> pivot_order;
};

// Rank, condition number, singular values and pivot order of J. A J with more columns than rows
// is rank-deficient (condition infinity); one without columns has rank 0 and condition 1.
Identifiability analyse_jacobian(const Eigen::MatrixXd& J, double rcond = 1e-6);

// The largest leading set of columns, in J's pivoted-QR order, whose sub-Jacobian has condition
// number <= max_condition (as analyse_jacobian computes it, with its default rcond: a
// sub-Jacobian with a singular value below 1e-6 of its largest counts as infinitely
// ill-conditioned), returned in increasing column index order. Empty if even the best
// determined column alone fails (a zero column).
std::vector<int> identifiable_subset(const Eigen::MatrixXd& J, double max_condition);

// Throws std::invalid_argument with a one-line message if J's parameters cannot all be
// determined: more columns than rows, rank < columns, or condition number > max_condition. The
// message gives the counts, the rank and the condition, and names the least determined
// parameters (the pivots after identifiable_subset's), e.g.
//   calibrate: 8 parameters cannot be determined from 6 target cells (Jacobian rank 5,
//   condition inf): fix or tie run_encode, row_update (the least determined)
// names[j] names column j (std::invalid_argument if the sizes differ).
void require_identifiable(const Eigen::MatrixXd& J, const std::vector<std::string>& names,
                          double max_condition);

} // namespace sortlast::app
