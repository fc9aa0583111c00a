// approximation.hpp: approximation errors of a loop against measured points (1995:40–43, 2020:90).
#pragma once

#include <span>

#include "model/curve.hpp"
#include "model/result.hpp"

namespace spmscan {

/// The four error estimates of the 1995 paper over all measured points, each on its own branch.
struct ApproximationErrors {
  double max_abs;           ///< Δ = max |y_model − y_measured| (1995:40), in y units
  double max_rel_percent;   ///< δ = Δ/by·100 % (1995:41)
  double mean_rel_percent;  ///< ⟨δ⟩ = mean |y_model − y_measured| / (2·by)·100 % (2020:90)
  double rms;               ///< σ = √(mean (y_model − y_measured)²) (1995:43), in y units
  int points;               ///< how many points were compared
  int ascending_points;     ///< of them on the ascending branch
  int beyond_range_points;  ///< points whose x lies outside the model branch's x range
};

/// Errors of curve c against measured points (x[i], y[i]) given in time order. The branch of each
/// point follows from the data: ascending where x is increasing (by the sign of the central
/// difference of x; at a turning point, the side it leaves to). y_model is branch_y() on that
/// branch. by for normalization is c.y_scale(). Rejects fewer than 3 points, mismatched lengths,
/// non-finite values and a constant x.
Result<ApproximationErrors> approximation_errors(const Curve& c, std::span<const double> x,
                                                 std::span<const double> y);

}  // namespace spmscan
