// fit.hpp: least-squares identification of a loop (1995:1 or 2020:13) from measured points.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <span>
#include <vector>

#include "fit/branches.hpp"
#include "model/approximation.hpp"
#include "model/loop_params.hpp"
#include "model/result.hpp"

namespace spmscan {

/// Which loop model is fitted.
enum class FitModel {
  k1995,      ///< (1995:1) with the shift (1995:5): a, bx, by, x0, y0; phase shifts and skew 0
  kImproved,  ///< (2020:13) with skew (2020:29) and shift: also Δα1, Δα2 and θ
};

/// Polled before every Levenberg–Marquardt iteration of a fit (fit_loop, fit_family): returning
/// true stops it — the run in progress and every later one end at once, so the fit returns soon
/// with what it reached (not converged); the caller that asked knows to discard it. A plain
/// callback (no threads here): the caller sets a flag from wherever it likes. Empty: never stops.
using FitStopCheck = std::function<bool()>;

/// How the fit is done. m, n: 0 chooses them automatically among the candidates by the lowest
/// BIC = N·ln(RSS/N) + k·ln N of the residuals in y (k the continuous parameters freed; (m, n)
/// with the same k differ only in RSS); any candidate within `bic_margin` of the lowest counts
/// as equally good (ΔBIC < 2: no positive evidence), and among those the one with the smallest
/// m + n (then the smallest n) wins — higher powers must earn their place. In the improved
/// model different (m, n) can span the very same loops (with phase shifts and skew, (1, 3),
/// (3, 1) and (3, 3) all give an x(α) of the 1st and 3rd harmonics), so the powers found there
/// describe a loop, not a unique truth.
struct FitOptions {
  FitModel model = FitModel::kImproved;       ///< the model fitted
  int m = 0;                                  ///< curvature power (odd ≥ 1); 0 = automatic
  int n = 0;                                  ///< type power (≥ 1); 0 = automatic
  std::vector<int> m_candidates{1, 3, 5, 7};  ///< m tried when m = 0
  std::vector<int> n_candidates{1, 3, 5};     ///< n tried when n = 0; add even n for Crescents
  double bic_margin = 2.0;    ///< BIC difference below which two candidates count as equal
  int refine_candidates = 3;  ///< automatic search: how many of the best fits in x are refined
  bool fit_shift = true;      ///< fit x0, y0 (1995:5); false keeps them at 0
  /// Improved model, n ≥ 2: fit the skew θ (2020:29). Whatever the option, parameters beyond
  /// the Fourier coefficients x(α) can reach for (m, n) are held at 0 — the skew first, then
  /// Δα2, then Δα1 — because they would trade off exactly (e.g. the skew for (3, 3)).
  bool fit_skew = true;
  bool refine_y = true;  ///< after the fit in x, refine on the residuals in y
  /// Tie the loop's extremes (y0 ± by and the extremes of x(α)) to the data's turning values
  /// (parabolas fitted at the turns) by four pseudo-observations weighted by their standard
  /// errors: a limit cycle turns at its saturation points (1995 §II.F). Off, the least squares
  /// may place the saturation points far beyond the data and fit the middle of a much larger
  /// loop (the real piezo loop: by = 75 µm for data of ±19.7 µm).
  bool pin_extent = true;
  ReversalOptions reversals;  ///< how turns of x and y are found in noisy data
  int max_evaluations = 400;  ///< per Levenberg–Marquardt run
  /// The (m, n) search and the first stages run on every k-th point, k chosen so that at most
  /// this many remain; the winner is then refined on all points (0: always all points).
  int screen_points = 1500;
  FitStopCheck should_stop;  ///< polled between iterations (FitStopCheck); empty: run to the end
};

/// Convergence of the last Levenberg–Marquardt run.
enum class FitStatus {
  kConverged,          ///< a relative tolerance on the error or the step was met
  kMaxEvaluations,     ///< stopped at max_evaluations
  kToleranceTooSmall,  ///< no further progress is possible in double precision (converged too)
  kFailed,             ///< the run could not proceed (degenerate Jacobian, no valid loop)
};

/// Name of a fit status: "converged", "max_evaluations", "tolerance_too_small", "failed".
const char* fit_status_name(FitStatus s);

/// One standard error (1σ) per fitted parameter, in the parameter's unit; 0 for a parameter
/// held fixed, +inf for one the data cannot determine (a zero singular value of J).
struct FitUncertainty {
  double a = 0, bx = 0, by = 0;             ///< of a, bx, by
  double dalpha1_rad = 0, dalpha2_rad = 0;  ///< of Δα1, Δα2
  double skew_theta_rad = 0;                ///< of θ (2020:29)
  double x0 = 0, y0 = 0;                    ///< of the shift
};

/// Outcome of one (m, n) candidate of the automatic search, evaluated on all points (the
/// search itself may have run on a subsample, FitOptions::screen_points).
struct FitCandidate {
  int m = 0, n = 0;             ///< the powers
  double rss = 0;               ///< Σ (y_model − y)², y units squared
  double bic = 0;               ///< N·ln(RSS/N) + k·ln N
  double mean_rel_percent = 0;  ///< ⟨δ⟩ (2020:90)
  bool refined = false;         ///< refined on residuals in y (else only fitted in x)
};

/// A fitted loop with its errors and the statistics of the fit.
struct FitResult {
  LoopParams params;  ///< the loop; dalpha3_rad = 0 (only Δα1 − Δα3, Δα2 − Δα3 are observable)
  /// Δ (1995:40), δ (1995:41), ⟨δ⟩ (2020:90), σ (1995:43) over all points, each on its own
  /// branch (see fit_loop); ascending_points counts the points where x rises, and
  /// beyond_range_points those whose x lies beyond the fitted loop's x range.
  ApproximationErrors errors{};
  /// 1σ standard errors from s²·(JᵀJ)⁻¹ at the optimum (J of the residuals in y and the
  /// anchors). They assume independent noise: a systematic misfit (the real loop) makes them
  /// optimistic.
  FitUncertainty uncertainty;
  /// Covariance in the order a, bx, by, Δα1, Δα2, θ, x0, y0 (rows of fixed parameters are 0).
  Eigen::Matrix<double, 8, 8> covariance = Eigen::Matrix<double, 8, 8>::Zero();
  int m = 0, n = 0;         ///< the powers fitted (also in params)
  int free_parameters = 0;  ///< k: continuous parameters fitted
  double residual_std = 0;  ///< s = √(RSS/(N − k)), y units
  double bic = 0;           ///< N·ln(RSS/N) + k·ln N of the result
  int iterations = 0;       ///< Levenberg–Marquardt iterations, all stages of this (m, n)
  int evaluations = 0;      ///< residual evaluations, all stages of this (m, n)
  FitStatus status = FitStatus::kFailed;  ///< convergence of the last stage
  bool converged = false;                 ///< status is kConverged or kToleranceTooSmall
  int x_reversals = 0;                    ///< turns of x found in the data
  int y_reversals = 0;                    ///< turns of y found (branches of the fit in x)
  std::vector<FitCandidate> candidates;   ///< every (m, n) tried, in the order tried
};

/// Fits the loop to the points (x[i], y[i]) given in time order: x the drive, y the response.
/// The data may start anywhere in the cycle, hold several cycles, be unevenly sampled and noisy.
/// The direction of x and of y at every point comes from their reversals (find_directions: a
/// hysteresis threshold on the smoothed signal, robust to noise). Stages, each Eigen's
/// Levenberg–Marquardt with an analytic Jacobian:
///   1. initial 1995 parameters read off the data (guess.hpp);
///   2. the fit in x: residuals x_model(y) − x of the closed-form inverse (1995:8 generalized,
///      as HceInverse), on the branch given by the direction of y, away from the saturation
///      points; the 1995 parameters first, then all free ones;
///   3. the fit in y: residuals y_model(x) − y with y_model the model's y at the point's x on the
///      arc of the loop where x moves as it moves at the point — the (2020:90) errors minimized.
/// Every (m, n) candidate runs stage 2, the refine_candidates best in BIC stage 3, and the pick
/// follows FitOptions (BIC, margin, simplest). With more than screen_points points this all runs
/// on a subsample and the pick repeats stage 3 on all points. The errors are stage 3's.
/// Errors name the field: too few points (< 20), mismatched lengths, NaN or inf, a constant
/// column, a drive or response without reversal, fewer than 5 points in one direction, a loop
/// that runs clockwise, bad options.
Result<FitResult> fit_loop(std::span<const double> x, std::span<const double> y,
                           const FitOptions& options = {});

}  // namespace spmscan
