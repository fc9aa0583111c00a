// family_fit.hpp: identification of a piecewise-linear family (backlash with gain, 2020:47).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "family/family.hpp"
#include "fit/branches.hpp"
#include "fit/fit.hpp"
#include "model/approximation.hpp"
#include "model/result.hpp"

namespace spmscan {

/// How a family is fitted.
struct FamilyFitOptions {
  /// The family fitted: one whose drive is x = bx·tri_s α (2020:47–56): "backlash_gain" (the
  /// universal form) or any of the named Fig. 20 loops, "threshold".
  std::string family = "backlash_gain";
  int max_iterations = 200;   ///< Levenberg–Marquardt iterations at most
  ReversalOptions reversals;  ///< how the turns of x are found in noisy data (as fit_loop)
  FitStopCheck should_stop;   ///< polled between iterations (FitStopCheck); empty: never
};

/// A fitted family loop.
struct FamilyFitResult {
  FamilySpec spec;                      ///< the loop found, every parameter set
  std::vector<std::string> keys;        ///< the parameters fitted, in the order of errors
  std::vector<double> standard_errors;  ///< 1σ of each fitted parameter (s²·(JᵀJ)⁻¹)
  std::vector<double> start_values;     ///< where the Levenberg–Marquardt began, per key
  ApproximationErrors errors{};         ///< Δ, δ, ⟨δ⟩ (2020:90), σ over all points
  double residual_std = 0;              ///< √(RSS/(N − k)), y units
  int iterations = 0;                   ///< Levenberg–Marquardt iterations
  bool converged = false;               ///< the solver met its tolerance
};

/// Fits the family's parameters to points (x[i], y[i]) in time order (x the drive, y the
/// response; noisy, any start, several cycles). The branch of each point comes from the
/// direction of x (reversals found as fit_loop finds them); the residual is y_model − y at the
/// point's α on that branch. Errors name the field: too few points, mismatched lengths, NaN,
/// no reversal, an unknown or unsupported family.
Result<FamilyFitResult> fit_family(std::span<const double> x, std::span<const double> y,
                                   const FamilyFitOptions& options = {});

}  // namespace spmscan
