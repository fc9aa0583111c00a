// creep_holds.hpp: a steps-and-holds record read into time bins per hold (internal to creep_fit).
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "fit/creep_fit.hpp"

namespace spmscan::creep_detail {

/// One time bin of one hold: the mean sensor reading over the bin, and the bin's mean time.
struct Observation {
  int hold = 0;      ///< index of the hold
  double t_s = 0.0;  ///< mean time of the bin's samples, s from sample 0
  double y = 0.0;    ///< mean sensor reading
};

/// A record prepared for the fit: the step time into every hold and the binned observations.
struct Prepared {
  std::vector<double> step_t;  ///< per hold: the middle of the ramp into it, s from sample 0
  std::vector<Observation> obs;
  double first_tau_s = 0.0;     ///< the shortest time after a step that is observed
  double span_s = 0.0;          ///< from the first step to the end of the last hold
  double before = 0.0;          ///< the sensor where the drive started to move into the first hold
  std::vector<double> befores;  ///< the same for every hold
  bool independent = false;     ///< CreepFitOptions::independent_holds

  int holds() const { return static_cast<int>(step_t.size()); }
  /// The first step whose creep reaches hold j: 0, or j for independent holds.
  int first(int j) const { return independent ? j : 0; }
  /// The column of the level the step into hold j starts from: L_{j−1} at column j (L_{−1} at
  /// 0), or, for independent holds, the hold's own starting level at column holds() + j.
  int prev_col(int j) const { return independent && j > 0 ? holds() + j : j; }
  /// Columns of the level vector: L_{−1}, L_0 … L_{J−1} (then the starting levels B_1 … B_{J−1}).
  int columns() const { return independent ? 2 * holds() : holds() + 1; }
};

/// Checks the record, the holds and the options; the error names the field.
std::optional<ParamError> check_record(std::span<const double> x, std::span<const double> y,
                                       double rate, std::span<const CreepHold> holds,
                                       const CreepFitOptions& o);

/// The first sample of the move into the hold starting at `begin` (no earlier than `lo`): back
/// from begin while the drive moves by more than tol/10 a sample.
std::size_t ramp_start(std::span<const double> x, std::size_t begin, std::size_t lo, double tol);

/// Step times of every hold and the binned observations (checked input).
Prepared prepare(std::span<const double> x, std::span<const double> y, double rate,
                 std::span<const CreepHold> holds, const CreepFitOptions& o);

/// 1 % of the largest |x|: the drive tolerance of a hold.
double default_tolerance(std::span<const double> x);

}  // namespace spmscan::creep_detail
