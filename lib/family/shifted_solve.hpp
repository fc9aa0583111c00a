// shifted_solve.hpp: roots of n equations in n unknowns by Powell's hybrid method (Eigen).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>

namespace spmscan {

/// The equations F(v) = 0: writes F(v) into f (sized like v); false where F is undefined.
using Equations = std::function<bool(const Eigen::VectorXd& v, Eigen::VectorXd& f)>;

/// A root of F near `start` by Eigen's HybridNonLinearSolver (forward-difference Jacobian), as
/// (2020:60) and the propeller conditions (2020:64, 68, 70, 72) need; empty unless every
/// |F_i| ≤ tol there.
std::optional<Eigen::VectorXd> solve_roots(const Equations& f, Eigen::VectorXd start,
                                           double tol = 1e-11);

/// A root of the scalar f on [lo, hi]: the first sign change on a grid of `grid` steps, polished
/// by solve_roots; empty when f does not change sign there or does not reach |f| ≤ tol.
std::optional<double> solve_scalar(const std::function<double(double)>& f, double lo, double hi,
                                   int grid = 256, double tol = 1e-11);

}  // namespace spmscan
