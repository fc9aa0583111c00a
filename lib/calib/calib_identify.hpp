// calib_identify.hpp: the identification pipeline of a calibration run, from the sensor only.
#pragma once

#include <span>

#include "calib/calib_correction.hpp"
#include "calib/calib_sequence.hpp"
#include "fit/creep_fit.hpp"
#include "fit/fit.hpp"
#include "fit/minor_law.hpp"
#include "fit/minor_split.hpp"
#include "hce/axis.hpp"
#include "model/result.hpp"

namespace spmscan {

/// How calib_identify fits. should_stop is polled between the stages and passed to the loop
/// and creep fits (FitStopCheck): a stop returns soon with `cancelled` set.
struct CalibIdentifyOptions {
  FitOptions loop;         ///< the major loop fit (its should_stop is replaced by the one below)
  CreepFitOptions creep;   ///< the creep fit (likewise)
  int loop_points = 5000;  ///< the recorded major cycles are thinned to at most this many points
  FitStopCheck should_stop;
};

/// Everything identified for one axis.
struct CalibIdentification {
  CreepFitResult creep;   ///< the creep law from the holds (creep.params for CreepModel::make)
  FitResult loop;         ///< the limit cycle, fitted on the recorded cycles with creep removed
  MinorSplitFit minor{};  ///< the scaled law's p from the decaying triangle (creep removed)
  MinorLawFit law{};      ///< the minor-loop law the data chose (fit_minor_law)
  HceOptions hce;         ///< the HCE options of the chosen law (law.chosen)
  /// correction.error_per_open_span of the chosen law (fit_error_per_open_span on the triangle
  /// and the reversal curves, creep removed): CorrectionParams::error_per_open_span.
  OpenSpanFit correction{};
  double mean_rel_percent = 0.0;  ///< ⟨δ⟩ (2020:90) of the loop fit
  /// The residual a compensation with this model is predicted to leave, RMS in % of the loop's
  /// range 2·by: √(σ_loop² + σ_creep² + (by/bx·σ_minor drive)²) of the three fits' residuals
  /// (σ (1995:43) of the loop, the creep fit's RMS, the minor law's drive RMS through the mean
  /// slope), as if independent.
  double predicted_residual_percent = 0.0;
  bool cancelled = false;  ///< should_stop ended it: discard the result
};

/// Identifies one axis from its calibration run: `sequence` as driven, `sensor` the position
/// sensor's reading at every sample (nothing else of the scanner is read). Stages: (1) the
/// creep law from the holds (fit_creep); (2) the whole sensor record deconvolved by it
/// (deconvolve_creep, from rest at the first sample) so that the loop fits do not count the
/// creep twice; (3) fit_loop on the recorded major cycles; (4) the minor-loop law on the
/// decaying triangle and the reversal curves; (5) correction.error_per_open_span under that
/// law from the same records. No I/O, no threads. Errors name the field ("sensor", "creep.…",
/// "loop.…", "minor.…").
Result<CalibIdentification> calib_identify(const CalibSequence& sequence,
                                           std::span<const double> sensor,
                                           const CalibIdentifyOptions& options = {});

}  // namespace spmscan
