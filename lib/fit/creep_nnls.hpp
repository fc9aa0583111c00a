// creep_nnls.hpp: non-negative least squares (Lawson–Hanson active set) for the creep mode weights.
#pragma once

#include <Eigen/Core>

namespace spmscan {

/// argmin ‖A·w − b‖ subject to w ≥ 0, by the active-set method of Lawson and Hanson (1974),
/// each passive-set solve by Eigen's column-pivoting QR. For the few columns of a creep mode
/// bank (≤ kMaxCreepModes). Stops after max_iterations outer iterations with what it has.
Eigen::VectorXd nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, int max_iterations = 200);

}  // namespace spmscan
