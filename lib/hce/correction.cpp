// correction.cpp: the slewed ramp to saturation, the hold, and the memory reset.
#include "hce/correction.hpp"

#include "model/param_check.hpp"

#include <cmath>
#include <string>

namespace spmscan {

double correction_error_estimate(const HceAxis& axis, const CorrectionParams& p) {
  const TurningPointMemory& m = axis.memory();
  double open = 0.0;
  for (int i = 1; i < m.depth(); ++i)
    open += std::abs(m.turning_point(i).y - m.turning_point(i - 1).y);
  if (m.depth() > 0) open += std::abs(m.y_prev() - m.turning_point(m.depth() - 1).y);
  return p.error_per_open_span * open;
}

Result<CompulsoryCorrection> CompulsoryCorrection::make(const CorrectionParams& p) {
  using check::bad;
  if (!(p.slew_v_per_s > 0.0 && std::isfinite(p.slew_v_per_s))) {
    return bad("slew_v_per_s", p.slew_v_per_s, "a finite number > 0 V/s");
  }
  if (!(p.settle_s >= 0.0 && p.settle_s <= CorrectionParams::kMaxSettleS))
    return bad("settle_s", p.settle_s, "0 … 60 s");
  if (!(p.sample_rate_hz >= 1.0 && p.sample_rate_hz <= 1e7)) {
    return bad("sample_rate_hz", p.sample_rate_hz, "1 … 1e7 Hz");
  }
  if (!(p.error_per_open_span >= 0.0 &&
        p.error_per_open_span <= CorrectionParams::kMaxErrorPerOpenSpan)) {
    return bad("error_per_open_span", p.error_per_open_span, "0 … 1");
  }
  CompulsoryCorrection c;
  c.p_ = p;
  return c;
}

void CompulsoryCorrection::start(const HceAxis& axis, double x_now, double at) {
  at_ = at > 0.0 ? 1.0 : -1.0;
  x_ = x_now;
  target_ = axis.inverse().saturation_drive(at_);
  const double max_step = p_.slew_v_per_s / p_.sample_rate_hz;
  const double dist = target_ - x_;
  step_ = dist >= 0.0 ? max_step : -max_step;
  hold_left_ = static_cast<int>(std::ceil(p_.settle_s * p_.sample_rate_hz));
  phase_ = Phase::kRamp;
}

double CompulsoryCorrection::next(HceAxis& axis) {
  if (phase_ == Phase::kRamp) {
    const double rest = target_ - x_;
    if (std::abs(rest) <= std::abs(step_)) {
      x_ = target_;
      phase_ = Phase::kHold;
    } else {
      x_ += step_;
    }
    return x_;
  }
  if (phase_ == Phase::kHold) {
    if (hold_left_-- <= 0) {
      axis.reset(at_);
      phase_ = Phase::kIdle;
    }
  }
  return x_;
}

int CompulsoryCorrection::samples_left() const {
  if (phase_ == Phase::kIdle) return 0;
  const int ramp = phase_ == Phase::kRamp
                       ? static_cast<int>(std::ceil(std::abs(target_ - x_) / std::abs(step_)))
                       : 0;
  return ramp + hold_left_ + 1;
}

}  // namespace spmscan
