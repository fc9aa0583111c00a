// loop.hpp: a validated smooth loop, evaluated at α in double precision or as a Jet.
#pragma once

#include <cmath>

#include "model/curve.hpp"
#include "model/jet.hpp"
#include "model/loop_params.hpp"

namespace spmscan {

/// A smooth hysteresis loop (2020:13) with its derived forms: tilt by rotation (2020:14), by skew
/// and curvature (2020:29–30), Bat / Astro (2020:26), shift (1995:5). Construct with Loop::make.
///
/// The tilt kernels of (2020:14, 29, 30) are written in the papers with all phase shifts zero as
/// sin α − sinⁿ α; spmscan uses σ − σⁿ with σ = sin(α + Δα3), which equals the paper's form at
/// zero shifts and still vanishes at y = 0 and y = ±by, so split and saturation points are kept.
class Loop final : public Curve {
 public:
  /// Validates p and precomputes the corrected parameters; the error names the bad field.
  static Result<Loop> make(const LoopParams& p);

  const LoopParams& params() const { return p_; }                  ///< the parameters as given
  CorrectedParams corrected() const { return {a_hat_, bx_hat_}; }  ///< â, b̂x (2020:23)

  /// x(α), y(α) for T = double or T = Jet.
  template <class T>
  CurvePoint<T> eval(T alpha) const {
    using std::abs, std::cos, std::sin;
    const T c1 = cos(alpha + p_.dalpha1_rad);
    const T s2 = sin(alpha + p_.dalpha2_rad);
    const T s3 = sin(alpha + p_.dalpha3_rad);
    T x = a_hat_ * ipow(c1, p_.m) + bx_hat_ * ipow(s2, p_.n);
    T y = p_.by * (p_.y_abs ? abs(s3) : ipow(s3, p_.y_power));
    if (tilt_x_ != 0.0 || tilt_y_ != 0.0) {
      const T g = s3 - ipow(s3, p_.n);  // tilt kernel: zero at split and saturation points
      x += tilt_x_ * g;
      y += tilt_y_ * g;
    }
    return {x + p_.x0, y + p_.y0};
  }

  /// Coefficient t of the tilt kernel σ − σⁿ in x (2020:14, 29, 30); 0 without tilt.
  double tilt_x() const { return tilt_x_; }
  /// Coefficient of the tilt kernel σ − σⁿ in y (2020:14, 30); 0 without rotation or curvature.
  double tilt_y() const { return tilt_y_; }

  /// True when y(α) = by·sin(α + Δα3) + y0 exactly: the closed-form inverse applies.
  bool harmonic_y() const { return tilt_y_ == 0.0 && p_.y_power == 1 && !p_.y_abs; }

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  double branch_start(Branch b) const override;
  double y_scale() const override { return p_.by; }

 private:
  explicit Loop(const LoopParams& p, CorrectedParams c);
  LoopParams p_;
  double a_hat_ = 0.0, bx_hat_ = 0.0;   // corrected parameters (2020:23)
  double tilt_x_ = 0.0, tilt_y_ = 0.0;  // coefficients of the tilt kernel in x and y
};

}  // namespace spmscan
