// creep_nnls.cpp: the Lawson–Hanson active-set iteration.
#include "fit/creep_nnls.hpp"

#include <Eigen/QR>
#include <limits>
#include <vector>

namespace spmscan {
namespace {

// Least squares on the passive columns only; the others are 0.
Eigen::VectorXd solve_passive(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                              const std::vector<bool>& passive) {
  std::vector<int> cols;
  for (int j = 0; j < static_cast<int>(passive.size()); ++j)
    if (passive[j]) cols.push_back(j);
  if (cols.empty()) return Eigen::VectorXd::Zero(a.cols());
  Eigen::MatrixXd ap(a.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c)
    ap.col(static_cast<Eigen::Index>(c)) = a.col(cols[c]);
  const Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(a.cols());
  for (std::size_t c = 0; c < cols.size(); ++c)
    z(cols[c]) = zp(static_cast<Eigen::Index>(c));
  return z;
}

}  // namespace

Eigen::VectorXd nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int max_iterations) {
  const Eigen::Index n = a.cols();
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  const double tol = 1e-12 * (a.norm() * b.norm() + 1e-300);
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::VectorXd grad = a.transpose() * (b - a * w);
    Eigen::Index best = -1;
    double gmax = tol;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!passive[j] && grad(j) > gmax) {
        gmax = grad(j);
        best = j;
      }
    }
    if (best < 0) break;  // Kuhn–Tucker conditions met
    passive[best] = true;
    for (int inner = 0; inner < 3 * n + 3; ++inner) {
      const Eigen::VectorXd z = solve_passive(a, b, passive);
      double alpha = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[j] && z(j) <= 0.0) alpha = std::min(alpha, w(j) / (w(j) - z(j)));
      }
      if (alpha == std::numeric_limits<double>::infinity()) {
        w = z;
        break;
      }
      w += alpha * (z - w);
      for (Eigen::Index j = 0; j < n; ++j) {
        if (passive[j] && w(j) <= 1e-15) {
          passive[j] = false;
          w(j) = 0.0;
        }
      }
    }
  }
  return w;
}

}  // namespace spmscan
