// inverse.hpp: the closed-form hysteresis compensation element — displacement to drive (1995:8).
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "model/loop.hpp"

namespace spmscan {

/// Outcome of inverting one target: inside the loop's output range, or clamped to its end.
enum class HceStatus : std::uint8_t {
  kOk = 0,           ///< the target lies within [−by, by] about y0
  kClampedLow = 1,   ///< below −by: the drive of the lower saturation point was returned
  kClampedHigh = 2,  ///< above +by: the drive of the upper saturation point was returned
};

/// The inverse of a loop whose y is by·sin(α + Δα3) + y0 (phase shifts, phase-shift tilt,
/// skew (2020:29), shift): x = â·C1^m + b̂x·S2^n + t·(s − sⁿ) + x0 with s = (y − y0)/by,
/// c = ±√(1 − s²) by branch, C1 = c·cos(Δα1−Δα3) − s·sin(Δα1−Δα3),
/// S2 = s·cos(Δα2−Δα3) + c·sin(Δα2−Δα3) (model-notes §3): one square root, no trigonometric call.
class HceInverse {
 public:
  /// Precomputes the coefficients; fails (naming the field) for a loop whose y is not harmonic.
  static Result<HceInverse> make(const Loop& loop);

  /// Drive for the normalized target s ∈ [−1, 1] on the branch of direction dir (+1 ascending,
  /// −1 descending), without the shift x0. s outside [−1, 1] is clamped.
  double drive_unit(double s, double dir) const {
    s = s < -1.0 ? -1.0 : (s > 1.0 ? 1.0 : s);
    const double r = 1.0 - s * s;
    const double c = dir * std::sqrt(r > 0.0 ? r : 0.0);
    const double c1 = c * cos13_ - s * sin13_;
    const double s2 = s * cos23_ + c * sin23_;
    double p1 = 1.0, p2 = 1.0, pn = 1.0;
    for (int k = 0; k < m_; ++k)
      p1 *= c1;
    for (int k = 0; k < n_; ++k)
      p2 *= s2;
    for (int k = 0; k < n_; ++k)
      pn *= s;
    return a_hat_ * p1 + bx_hat_ * p2 + tilt_ * (s - pn);
  }

  /// Drive for the target y on the branch of direction dir; status says whether y was clamped.
  double drive(double y, double dir, HceStatus* status = nullptr) const {
    const double s = (y - y0_) * inv_by_;
    if (status)
      *status =
          s < -1.0 ? HceStatus::kClampedLow : (s > 1.0 ? HceStatus::kClampedHigh : HceStatus::kOk);
    return drive_unit(s, dir) + x0_;
  }

  /// The same as drive_unit for a block: x[i] = drive_unit(s[i], dir[i]). Bit-identical to the
  /// single-sample call; written as passes over the block so that the compiler vectorizes it.
  void drive_unit_block(std::span<const double> s, std::span<const double> dir,
                        std::span<double> x) const;

  /// Drive at the saturation point of direction dir: the end of the ascending (+1) or descending
  /// (−1) branch, i.e. x at y = y0 ± by.
  double saturation_drive(double dir) const { return drive_unit(dir, dir) + x0_; }

  double by() const { return 1.0 / inv_by_; }  ///< the loop's by
  double x0() const { return x0_; }            ///< the loop's x shift
  double y0() const { return y0_; }            ///< the loop's y shift

 private:
  HceInverse() = default;
  double a_hat_ = 0, bx_hat_ = 0, tilt_ = 0;
  double cos13_ = 1, sin13_ = 0, cos23_ = 1, sin23_ = 0;
  double inv_by_ = 1, x0_ = 0, y0_ = 0;
  int m_ = 1, n_ = 1;
};

}  // namespace spmscan
