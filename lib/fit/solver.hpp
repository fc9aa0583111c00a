// solver.hpp: Eigen's Levenberg–Marquardt on the free parameters of a residual object; covariance.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fit/fit.hpp"
#include "fit/residuals.hpp"

namespace spmscan::fit_detail {

/// Outcome of one Levenberg–Marquardt run.
struct LmRun {
  Theta p{};                              ///< the parameters reached (all of them)
  FitStatus status = FitStatus::kFailed;  ///< why it stopped
  int iterations = 0;                     ///< steps (Jacobian evaluations)
  int evaluations = 0;                    ///< residual and Jacobian evaluations
};

/// Levenberg–Marquardt (Eigen's MINPACK port, the lmstr variant that keeps only a k × k
/// triangle) on the parameters listed in `free`, the others held at their value in `start`.
/// Converged when a step would lower the sum of squares by less than 0.01/N of it (about 1 % of
/// one point's share) or the step is below √ε of the parameters; where the parameters give no
/// loop the residuals are a large constant, so the step is rejected. `should_stop` is polled
/// before every iteration; true ends the run there (status kFailed).
LmRun run_lm(const YResiduals& res, const Theta& start, const std::vector<int>& free,
             int max_evaluations, const FitStopCheck& should_stop = {});
/// The same for the residuals in x.
LmRun run_lm(const XResiduals& res, const Theta& start, const std::vector<int>& free,
             int max_evaluations, const FitStopCheck& should_stop = {});

/// True for the statuses that mean a minimum was reached.
bool converged(FitStatus s);

/// Covariance s²·(JᵀJ)⁻¹ of the columns of J by its SVD; a direction with a zero singular value
/// (relative to the largest) is left out and the parameters it involves are flagged in `unknown`.
Eigen::MatrixXd covariance(const Eigen::MatrixXd& jac, double s2, std::vector<bool>& unknown);

}  // namespace spmscan::fit_detail
