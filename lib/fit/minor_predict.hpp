// minor_predict.hpp: a loop model judged on a record it was not fitted to — prediction errors.
#pragma once

#include <span>

#include "hce/minor_law.hpp"
#include "model/loop_params.hpp"
#include "model/result.hpp"

namespace spmscan {

/// How far a forward prediction lies from a record, in % of the record's displacement range.
struct PredictionError {
  double mean_percent = 0.0;  ///< mean |ŷ − y − offset|
  double max_percent = 0.0;   ///< max |ŷ − y − offset|
  double rms = 0.0;           ///< RMS of ŷ − y − offset, y units
  double offset = 0.0;  ///< the constant removed: mean(ŷ − y) (a record's zero is arbitrary)
};

/// Runs the forward model (HceForward) of `loop` under `options` from its lower saturation
/// point through the warm-up drive (the history before the record, unscored — e.g. one cycle
/// of the record's own drive for a periodic one), then over the record's drive x, and compares
/// the prediction with the record's displacement y up to a constant offset (each record's
/// displacement may start at its own zero). Errors name the field.
Result<PredictionError> prediction_error(const LoopParams& loop, const HceOptions& options,
                                         std::span<const double> warmup, std::span<const double> x,
                                         std::span<const double> y);

}  // namespace spmscan
