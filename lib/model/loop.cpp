// loop.cpp: construction of a Loop and the tilt-kernel coefficients of (2020:14, 29, 30).
#include "model/loop.hpp"

#include <cmath>
#include <numbers>

namespace spmscan {

Loop::Loop(const LoopParams& p, CorrectedParams c) : p_(p), a_hat_(c.a_hat), bx_hat_(c.bx_hat) {
  if (p.rotation_theta_rad != 0.0) {  // (2020:14)
    const double s = std::sin(p.rotation_theta_rad), co = std::cos(p.rotation_theta_rad);
    tilt_x_ = s * (p.bx * s + p.by * co);
    tilt_y_ = s * (p.bx * co - p.by * s);
  } else {  // (2020:30); with κ = 0 it is (2020:29)
    const double tk = std::tan(p.skew_kappa_rad);
    tilt_x_ = std::tan(p.skew_theta_rad) * (p.bx * tk + p.by);
    tilt_y_ = p.bx * tk;
  }
}

Result<Loop> Loop::make(const LoopParams& p) {
  auto v = validate(p);
  if (!v) return v.error();
  return Loop(p, corrected_params(p).value());
}

double Loop::branch_start(Branch b) const {
  // The ascending branch runs from y = −by (α + Δα3 = −π/2) to y = +by (α + Δα3 = +π/2).
  const double start = -std::numbers::pi / 2 - p_.dalpha3_rad;
  return b == Branch::kAscending ? start : start + std::numbers::pi;
}

}  // namespace spmscan
