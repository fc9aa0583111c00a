// creep_fit.hpp: identification of creep (log law or a mode bank) from steps and holds of a sensor.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "fit/fit.hpp"
#include "hce/creep.hpp"
#include "model/result.hpp"

namespace spmscan {

/// Samples [begin, end) of a record over which the drive is held constant.
struct CreepHold {
  std::size_t begin = 0;  ///< first sample of the hold
  std::size_t end = 0;    ///< one past its last sample
};

/// The holds of a drive record: runs of at least min_hold_s over which the drive stays within
/// `tolerance` (drive units; ≤ 0: 1 % of the largest |x|) of the run's first sample.
std::vector<CreepHold> find_holds(std::span<const double> x, double sample_rate_hz,
                                  double min_hold_s = 0.5, double tolerance = 0.0);

/// How fit_creep and predict_holds read a record.
struct CreepFitOptions {
  double settle_s = 0.005;   ///< skipped at the start of every hold (mechanical ringing); ≥ 0
  int bins_per_hold = 40;    ///< log-spaced time bins a hold is averaged into; 4 … 1000
  int modes_per_decade = 2;  ///< density of the fixed τ grid of the mode bank; 1 … 4
  double bic_margin = 2.0;   ///< the mode bank must lower the BIC by this much to be chosen
  int alternations = 12;     ///< rounds of levels ↔ creep least squares; 1 … 100
  /// predict_holds: the start of each hold (after settle_s) from which its hysteretic level is
  /// estimated; the prediction is judged on the rest of the hold.
  double level_window_s = 0.5;
  /// Each hold its own history: the creep of hold j comes from the step into it alone, from the
  /// sensor's reading where the drive began to move (earlier steps ignored). For records whose
  /// holds are separated by events the law does not describe (a ceramic switching its
  /// polarization in between); off, every step's creep runs on through all later holds.
  bool independent_holds = false;
  FitStopCheck should_stop;  ///< polled between candidates; a stop returns what was reached
};

/// One law's fit: its parameters and its residual on the hold observations.
struct CreepLawFit {
  CreepParams params;  ///< ready for CreepModel::make
  double rms = 0.0;    ///< RMS residual of the hold observations, y units
  double bic = 0.0;    ///< N·ln(RSS/N) + k·ln N, k counting the levels and the law's parameters
  int parameters = 0;  ///< the law's own parameters (2 for the log law, nonzero w_k for modes)
};

/// What fit_creep found.
struct CreepFitResult {
  CreepModelLaw law =
      CreepModelLaw::kLog;  ///< the law chosen by the BIC (log unless modes beat it)
  CreepParams params;       ///< the chosen law's parameters
  CreepLawFit log;          ///< the log law (γ, t0)
  CreepLawFit modes;        ///< the bank of non-negative modes at fixed log-spaced τ
  /// The hysteretic (instantaneous) displacement of each hold, y units; levels[0] is the level
  /// before the first hold, levels[j + 1] that of hold j (independent_holds: each hold's own
  /// starting level is the sensor's reading where the drive began to move into it).
  std::vector<double> levels;
  int observations = 0;   ///< time bins fitted
  double step_rms = 0.0;  ///< RMS of the level steps, y units (to make rms relative)
  bool stopped = false;   ///< should_stop ended the search early (discard the result)
};

/// Fits creep to a record of steps and holds: x the drive, y the sensor, both at
/// sample_rate_hz, the holds given (e.g. find_holds or the calibration sequence's tags); the
/// record should start at rest or with its first hold long after the last move. Model: the
/// hysteretic displacement is a constant level L_j on hold j, stepping at the middle of the
/// ramp into it; y = L_j + Σ_{i≤j} (L_i − L_{i−1})·c(t − t_i) with c the law's step creep
/// (CreepModel::step_creep). Each hold is averaged into log-spaced time bins (noise), then the
/// levels and the law are found by alternating linear least squares: (a) log law: γ in closed
/// form for each t0 of a grid (six per decade over 1e-4 … 10 s); (b) modes: w_k ≥ 0 by NNLS at
/// τ_k log-spaced from the first observed time to ten times the record. The law with the lower
/// BIC (by bic_margin for the modes) is chosen. Errors name the field.
Result<CreepFitResult> fit_creep(std::span<const double> x, std::span<const double> y,
                                 double sample_rate_hz, std::span<const CreepHold> holds,
                                 const CreepFitOptions& options = {});

/// How well a creep law predicts the holds of a record it was not fitted to.
struct HoldPrediction {
  double mean_abs_error = 0.0;  ///< mean |y − predicted| over the judged samples, y units
  double max_abs_error = 0.0;   ///< max of the same
  double range = 0.0;           ///< max y − min y of the record, y units
  double mean_percent = 0.0;    ///< mean_abs_error in % of range
  double max_percent = 0.0;     ///< max_abs_error in % of range
  std::size_t samples = 0;      ///< samples judged
};

/// Predicts each hold of (x, y) with the creep law `params` (nullptr: no creep model, each hold
/// constant): the level of hold j from its first level_window_s (given the earlier levels and
/// the law), the level before the first hold read where the drive started to move into it,
/// then the rest of the hold predicted and compared with y. Errors name the field.
Result<HoldPrediction> predict_holds(const CreepParams* params, std::span<const double> x,
                                     std::span<const double> y, double sample_rate_hz,
                                     std::span<const CreepHold> holds,
                                     const CreepFitOptions& options = {});

/// The hysteretic part of a sensor record with creep inside: h[i] = y[i] − creep(h[0..i−1]),
/// CreepModel::compensate run over the record from rest at y[0] — so that a loop fitted to h
/// does not count the creep twice. params.sample_rate_hz must be the record's rate.
Result<std::vector<double>> deconvolve_creep(const CreepParams& params, std::span<const double> y);

}  // namespace spmscan
