// correction.hpp: the compulsory correction — drive to a saturation point, re-initialize memory.
#pragma once

#include "hce/axis.hpp"

namespace spmscan {

/// Settings of the compulsory correction (1995 end of §III).
struct CorrectionParams {
  double slew_v_per_s = 1000.0;       ///< drive slew limit on the way out and back; > 0
  double settle_s = 0.05;             ///< hold at the saturation drive before the reset; ≥ 0
  double sample_rate_hz = 10000.0;    ///< rate of the samples produced; 1 … 1e7 Hz
  double error_per_open_span = 0.01;  ///< estimated error per unit of open minor-loop span; ≥ 0

  static constexpr double kMaxSettleS = 60.0;          ///< settle_s, longest
  static constexpr double kMaxErrorPerOpenSpan = 1.0;  ///< error_per_open_span, largest
};

/// The estimated accumulated error of an axis's memory: error_per_open_span × the summed y-span
/// of the minor loops still open. A loop that closes (wipe-out) takes its error with it, as the
/// return-point memory of the real scanner does; loops left open by changes of the window
/// (1995 end of §III: "frequent changing the model parameters") add up.
double correction_error_estimate(const HceAxis& axis, const CorrectionParams& p);

/// Drives the scanner from its present drive to the saturation drive at the slew limit, holds
/// it for the settle time and then re-initializes the axis memory there. The caller renders
/// next() sample by sample (or between frames) until done(); the drive ramps, never jumps.
class CompulsoryCorrection {
 public:
  /// Validates the settings (naming the field).
  static Result<CompulsoryCorrection> make(const CorrectionParams& p);

  /// Begins a correction from drive x_now towards the saturation point `at` (−1 lower, +1 upper).
  void start(const HceAxis& axis, double x_now, double at);

  /// The next drive sample; on the last one the axis memory is reset at the saturation point.
  double next(HceAxis& axis);

  bool done() const { return phase_ == Phase::kIdle; }  ///< true when no correction is running
  int samples_left() const;                             ///< samples until done()

 private:
  CompulsoryCorrection() = default;
  enum class Phase { kIdle, kRamp, kHold };
  CorrectionParams p_{};
  Phase phase_ = Phase::kIdle;
  double x_ = 0, target_ = 0, step_ = 0, at_ = -1;
  int hold_left_ = 0;
};

}  // namespace spmscan
