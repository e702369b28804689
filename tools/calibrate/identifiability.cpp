#include "tools/calibrate/identifiability.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <stdexcept>

namespace sortlast::app {

Identifiability analyse_jacobian(const Eigen::MatrixXd& J, double rcond) {
  if (!J.allFinite()) throw std::invalid_argument("identifiability: non-finite Jacobian");
  Identifiability out;
  const Eigen::Index cols = J.cols();
  if (cols == 0) {
    out.condition = 1.0;
    return out;
  }
  if (J.rows() > 0) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J); // singular values only
    const Eigen::VectorXd& s = svd.singularValues();
    out.singular_values.assign(s.data(), s.data() + s.size());
    for (const double v : out.singular_values)
      if (v > rcond * out.singular_values.front()) ++out.rank;
  }
  out.condition = out.rank < cols ? std::numeric_limits<double>::infinity()
                                  : out.singular_values.front() / out.singular_values.back();
  if (J.rows() > 0) {
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J);
    const auto& perm = qr.colsPermutation().indices();
    out.pivot_order.assign(perm.data(), perm.data() + perm.size());
  } else {
    for (int j = 0; j < static_cast<int>(cols); ++j)
      out.pivot_order.push_back(j);
  }
  return out;
}

std::vector<int> identifiable_subset(const Eigen::MatrixXd& J, double max_condition) {
  const std::vector<int> order = analyse_jacobian(J).pivot_order;
  // The condition number of a set of columns can only grow as columns are added (the singular
  // values interlace), so the largest passing leading set ends at the first failure.
  std::size_t k = 0;
  while (k < order.size()) {
    Eigen::MatrixXd sub(J.rows(), static_cast<Eigen::Index>(k + 1));
    for (std::size_t c = 0; c <= k; ++c)
      sub.col(static_cast<Eigen::Index>(c)) = J.col(order[c]);
    if (!(analyse_jacobian(sub).condition <= max_condition)) break;
    ++k;
  }
  std::vector<int> subset(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(k));
  std::sort(subset.begin(), subset.end());
  return subset;
}

void require_identifiable(const Eigen::MatrixXd& J, const std::vector<std::string>& names,
                          double max_condition) {
  if (names.size() != static_cast<std::size_t>(J.cols()))
    throw std::invalid_argument(
        fmt::format("identifiability: {} names for {} Jacobian columns", names.size(), J.cols()));
  const Identifiability a = analyse_jacobian(J);
  const Eigen::Index cols = J.cols(), rows = J.rows();
  if (cols <= rows && a.rank == cols && a.condition <= max_condition) return;
  const std::vector<int> kept = identifiable_subset(J, max_condition);
  std::vector<std::string> dropped;
  for (const int j : a.pivot_order)
    if (!std::binary_search(kept.begin(), kept.end(), j))
      dropped.push_back(names[static_cast<std::size_t>(j)]);
  if (dropped.empty()) // only at the rounding boundary of max_condition: the last pivot
    dropped.push_back(names[static_cast<std::size_t>(a.pivot_order.back())]);
  throw std::invalid_argument(fmt::format(
      "calibrate: {} parameter{} cannot be determined from {} target cell{} (Jacobian rank {}, "
      "condition {:.3g}, at most {:.3g} allowed): fix or tie {} (the least determined)",
      cols, cols == 1 ? "" : "s", rows, rows == 1 ? "" : "s", a.rank, a.condition, max_condition,
      fmt::join(dropped, ", ")));
}

} // namespace sortlast::app
