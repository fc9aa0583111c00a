// characteristic.hpp: the static characteristic — y on a given branch for a given x.
#pragma once

#include <array>

#include "model/curve.hpp"

namespace spmscan {

/// How a branch value was found.
enum class BranchStatus {
  kOk,          ///< x lies on the branch; y is exact to the solver tolerance
  kBelowRange,  ///< x is below every x of the branch: y of the branch's lowest-x end
  kAboveRange,  ///< x is above every x of the branch: y of the branch's highest-x end
};

/// Most roots one branch can have for one x (a non-monotonic branch, e.g. m = 1 near saturation).
inline constexpr int kMaxBranchRoots = 8;

/// One solution x(α) = x on a branch.
struct BranchRoot {
  double alpha;  ///< the parameter α of the root
  double y;      ///< y(α)
};

/// Every root on one branch, in the order of α along the branch.
struct BranchRoots {
  std::array<BranchRoot, kMaxBranchRoots> roots{};  ///< roots[0 … count)
  int count = 0;                                    ///< how many were found
};

/// The value of the static characteristic: one y for a given x on a branch.
struct BranchValue {
  double y;             ///< the output y
  double alpha;         ///< the parameter α where it lies
  BranchStatus status;  ///< kOk, or which end of the range x was clamped to
  int root_count;       ///< how many roots the branch has at this x (> 1: not monotonic)
};

/// Every α on branch b where x(α) = x (sampled bracketing, then Brent's method).
BranchRoots branch_roots(const Curve& c, Branch b, double x);

/// y on branch b for input x. Where the branch is not monotonic the first root along the branch
/// is taken (the one reached first when x moves in the branch's direction); outside the branch's
/// x range the nearest end of the branch is returned with the status saying so. Never NaN.
BranchValue branch_y(const Curve& c, Branch b, double x);

/// Like branch_y, but where there are several roots the one nearest to alpha_hint (the root
/// continuous with a previous α).
BranchValue branch_y_near(const Curve& c, Branch b, double x, double alpha_hint);

}  // namespace spmscan
