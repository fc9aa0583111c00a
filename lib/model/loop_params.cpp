// loop_params.cpp: validation of the loop parameter object and the corrected parameters (2020:23).
#include "model/loop_params.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "model/jet.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::num;

// Below this |denominator| of (2020:23) the corrected parameters blow up past any useful range.
constexpr double kMinCorrectionDenominator = 1e-9;
// Tilt and skew angles must stay clear of ±π/2, where tan θ diverges.

}  // namespace

const char* loop_type_name(LoopType t) {
  switch (t) {
    case LoopType::kLeaf:
      return "leaf";
    case LoopType::kCrescent:
      return "crescent";
    case LoopType::kClassical:
      return "classical";
  }
  return "?";
}

Result<CorrectedParams> corrected_params(const LoopParams& p) {
  const double d13 = p.dalpha1_rad - p.dalpha3_rad;
  const double d23 = p.dalpha2_rad - p.dalpha3_rad;
  const double s1 = ipow(std::sin(d13), p.m), c1 = ipow(std::cos(d13), p.m);
  const double s2 = ipow(std::sin(d23), p.n), c2 = ipow(std::cos(d23), p.n);
  const double den = s1 * s2 + c1 * c2;  // (2020:23) common denominator
  if (!(std::abs(den) >= kMinCorrectionDenominator)) {
    return ParamError{"dalpha1_rad, dalpha2_rad, dalpha3_rad",
                      num(p.dalpha1_rad) + ", " + num(p.dalpha2_rad) + ", " + num(p.dalpha3_rad),
                      "phase shifts whose (2020:23) denominator |sin^m(Δα1−Δα3)·sin^n(Δα2−Δα3) + "
                      "cos^m(Δα1−Δα3)·cos^n(Δα2−Δα3)| ≥ 1e-9",
                      "the denominator is " + num(den) + ": the corrected â, b̂x are singular"};
  }
  return CorrectedParams{(p.a * c2 - p.bx * s2) / den, (p.a * s1 + p.bx * c1) / den};
}

Result<LoopParams> validate(const LoopParams& p) {
  const struct {
    const char* name;
    double v;
  } finite[] = {{"a", p.a},
                {"bx", p.bx},
                {"by", p.by},
                {"dalpha1_rad", p.dalpha1_rad},
                {"dalpha2_rad", p.dalpha2_rad},
                {"dalpha3_rad", p.dalpha3_rad},
                {"rotation_theta_rad", p.rotation_theta_rad},
                {"skew_theta_rad", p.skew_theta_rad},
                {"skew_kappa_rad", p.skew_kappa_rad},
                {"x0", p.x0},
                {"y0", p.y0}};
  for (const auto& f : finite) {
    if (!std::isfinite(f.v)) return bad(f.name, f.v, "a finite number");
  }
  if (!(p.a >= 0.0)) return bad("a", p.a, "a ≥ 0 (split point; 0 is the unsplit loop)");
  if (!(p.bx > 0.0)) return bad("bx", p.bx, "bx > 0 (saturation point)");
  if (!(p.by > 0.0)) return bad("by", p.by, "by > 0 (saturation point)");
  if (p.m < 1 || p.m > kMaxPower || p.m % 2 == 0) {
    return bad("m", p.m, "an odd integer 1 … 99");
  }
  if (p.n < 1 || p.n > kMaxPower) return bad("n", p.n, "an integer 1 … 99");
  if (p.y_power < 1 || p.y_power > kMaxPower) {
    return bad("y_power", p.y_power, "an integer 1 … 99 (1 plain, even Bat, odd ≥ 3 Astro)");
  }
  if (p.y_abs && p.y_power != 1) {
    return bad("y_power", p.y_power, "1 when y_abs is true",
               "the 1995 Bat |y| and the 2020 Bat sin^k are alternatives");
  }
  const struct {
    const char* name;
    double v;
  } angles[] = {{"rotation_theta_rad", p.rotation_theta_rad},
                {"skew_theta_rad", p.skew_theta_rad},
                {"skew_kappa_rad", p.skew_kappa_rad}};
  for (const auto& f : angles) {
    if (!(std::abs(f.v) <= kMaxTiltRad)) return bad(f.name, f.v, "|angle| < π/2 rad");
  }
  if (p.rotation_theta_rad != 0.0 && (p.skew_theta_rad != 0.0 || p.skew_kappa_rad != 0.0)) {
    return bad("rotation_theta_rad", p.rotation_theta_rad,
               "0 when skew_theta_rad or skew_kappa_rad is set",
               "tilt by rotation (2020:14) and by skew (2020:29-30) are alternatives");
  }
  auto c = corrected_params(p);
  if (!c) return c.error();
  return p;
}

double dalpha1_for_tilt(double a, double by, int m, double theta_rad) {
  return -std::atan(by * std::tan(theta_rad) / (m * a));  // (2020:17)
}

}  // namespace spmscan
