// calib_correction.hpp: the compulsory correction's error_per_open_span, identified from records.
#pragma once

#include <cstddef>
#include <span>

#include "fit/minor_law.hpp"
#include "hce/minor_law.hpp"
#include "model/loop_params.hpp"
#include "model/result.hpp"

namespace spmscan {

/// The quantile of |ŷ − y| / open span that fit_error_per_open_span reports: the estimate
/// then bounds the error on nine samples in ten — a threshold's input, so erring high.
inline constexpr double kOpenSpanQuantile = 0.9;

/// What fit_error_per_open_span found.
struct OpenSpanFit {
  /// The error the model leaves per unit of open minor-loop span (nm per nm): the
  /// kOpenSpanQuantile quantile of |ŷ − y| / span over the samples with a span of at least 5 %
  /// of the loop's range, clamped to 0 … CorrectionParams::kMaxErrorPerOpenSpan.
  double error_per_open_span = 0.0;
  double mean_error_nm = 0.0;  ///< mean |ŷ − y| over the samples fitted, y units
  std::size_t samples = 0;     ///< samples fitted
};

/// Identifies correction.error_per_open_span: the forward model of `loop` under `options` (the
/// law the HCE will use) is run on each record's drive from its saturation point; at every
/// sample the error |ŷ − y| is divided by the summed displacement span of the minor loops the
/// HCE's memory would hold open there (correction_error_estimate's rule, of an HCE driven to
/// ŷ), and the upper quantile of that ratio is the coefficient: correction_error_estimate
/// with it then bounds the model's error on most samples. Records marked near_full are
/// skipped (their loops close at saturation). Errors name the field ("records[2].y").
Result<OpenSpanFit> fit_error_per_open_span(const LoopParams& loop, const HceOptions& options,
                                            std::span<const MinorRecord> records);

}  // namespace spmscan
