// mechanics.hpp: the scanner's mechanical response — first- or second-order, exactly discretized.
#pragma once

#include <string>

#include "model/result.hpp"

namespace spmscan {

/// Parameters of the mechanical response from the quasi-static displacement to the position.
struct MechanicsConfig {
  int order = 2;                 ///< 0 off (position = quasi-static displacement), 1 or 2
  double frequency_Hz = 1000.0;  ///< order 1: corner; order 2: natural frequency f_n
  double damping = 0.2;  ///< ζ of order 2 (0.707: f_n is the −3 dB bandwidth); 1e-3 … 10
};

/// Checks every field; the error names it as prefix + field (e.g. "mechanics.damping").
Result<MechanicsConfig> validate(const MechanicsConfig& c, const std::string& prefix = {});

/// ẍ = ω²(u − x) − 2ζω·ẋ (order 2) or ẋ = ω(u − x) (order 1) with unit static gain, discretized
/// by the exact zero-order hold: the input is held for one sample period and step() returns
/// the position at its end. The ZOH is exact for any ω·dt, so the scheme is stable at every
/// sample rate (a resonance above Nyquist is simply aliased, as a real sampled one would be).
class Mechanics {
 public:
  /// Validates the parameters and computes the transition matrix for the sample rate.
  static Result<Mechanics> make(const MechanicsConfig& c, double sample_rate_Hz);

  /// At rest at position x.
  void reset(double x) {
    x_ = x;
    v_ = 0.0;
  }

  /// Advances one sample with input u held; returns the position at the end of the sample.
  double step(double u) {
    const double x = phi_[0] * x_ + phi_[1] * v_ + gam_[0] * u;
    const double v = phi_[2] * x_ + phi_[3] * v_ + gam_[1] * u;
    x_ = x;
    v_ = v;
    return x_;
  }

  double position() const { return x_; }  ///< the position after the last step
  double velocity() const { return v_; }  ///< its rate of change, per second

 private:
  Mechanics() = default;
  // (x, v)' = φ·(x, v) + γ·u; for order 0, x' = u.
  double phi_[4] = {0.0, 0.0, 0.0, 0.0}, gam_[2] = {1.0, 0.0};
  double x_ = 0.0, v_ = 0.0;
};

}  // namespace spmscan
